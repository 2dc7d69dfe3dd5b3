#pragma once
// A thin RAII layer over the HDF5 C API: 1-D and N x 3 datasets of doubles and 64-bit integers,
// and scalar attributes. Used for snapshots and checkpoints (DESIGN.md §5).
#include <cstdint>
#include <string>
#include <vector>

#include "core/vec3.h"

namespace airgrain {

class Hdf5File {
public:
  enum class Mode { create, read };
  Hdf5File(const std::string& path, Mode mode);
  ~Hdf5File();
  Hdf5File(const Hdf5File&) = delete;
  Hdf5File& operator=(const Hdf5File&) = delete;

  void write(const std::string& name, const std::vector<double>& data);
  void write(const std::string& name, const std::vector<std::int64_t>& data);
  void write(const std::string& name, const std::vector<std::int32_t>& data);
  void write(const std::string& name, const std::vector<Vec3>& data); // N x 3
  void write_attribute(const std::string& name, double v);
  void write_attribute(const std::string& name, std::int64_t v);
  void write_attribute(const std::string& name, const std::string& v);

  bool has(const std::string& name) const;           // a dataset
  bool has_attribute(const std::string& name) const; // a scalar attribute of the file
  std::vector<double> read_doubles(const std::string& name) const;
  std::vector<std::int64_t> read_int64(const std::string& name) const;
  std::vector<std::int32_t> read_int32(const std::string& name) const;
  std::vector<Vec3> read_vec3(const std::string& name) const;
  double read_attribute_double(const std::string& name) const;
  std::int64_t read_attribute_int64(const std::string& name) const;
  std::string read_attribute_string(const std::string& name) const;

  // Makes sure everything is on disk (before an atomic rename).
  void flush();
  const std::string& path() const { return path_; }

private:
  void make_groups(const std::string& name);
  std::string path_;
  long long file_ = -1; // hid_t
};

} // namespace airgrain
