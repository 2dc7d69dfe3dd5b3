#include "core/hdf5_file.h"

#include <hdf5.h>

#include <stdexcept>

namespace airgrain {

namespace {
void check(herr_t status, const std::string& what, const std::string& path) {
  if (status < 0) throw std::runtime_error("HDF5: " + what + " failed for '" + path + "'");
}
} // namespace

Hdf5File::Hdf5File(const std::string& path, Mode mode) : path_(path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // errors become exceptions below
  if (mode == Mode::create)
    file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  else
    file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_ < 0) throw std::runtime_error("HDF5: cannot open '" + path + "'");
}

Hdf5File::~Hdf5File() {
  if (file_ >= 0) H5Fclose(file_);
}

void Hdf5File::flush() {
  check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flush", path_);
}

void Hdf5File::make_groups(const std::string& name) {
  std::size_t pos = 0;
  while ((pos = name.find('/', pos + 1)) != std::string::npos) {
    const std::string g = name.substr(0, pos);
    if (H5Lexists(file_, g.c_str(), H5P_DEFAULT) <= 0) {
      const hid_t gid = H5Gcreate2(file_, g.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      if (gid < 0) throw std::runtime_error("HDF5: cannot create group " + g);
      H5Gclose(gid);
    }
  }
}

namespace {
void write_array(hid_t file, const std::string& path, const std::string& name, hid_t type,
                 const void* data, hsize_t rows, hsize_t cols) {
  hsize_t dims[2] = {rows, cols};
  const hid_t space = H5Screate_simple(cols > 1 ? 2 : 1, dims, nullptr);
  const hid_t set =
      H5Dcreate2(file, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (set < 0) {
    H5Sclose(space);
    throw std::runtime_error("HDF5: cannot create dataset " + name + " in '" + path + "'");
  }
  herr_t st = 0;
  if (rows > 0) st = H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  H5Dclose(set);
  H5Sclose(space);
  check(st, "write " + name, path);
}

template <class T>
std::vector<T> read_array(hid_t file, const std::string& path, const std::string& name, hid_t type,
                          hsize_t cols) {
  const hid_t set = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  if (set < 0) throw std::runtime_error("HDF5: no dataset " + name + " in '" + path + "'");
  const hid_t space = H5Dget_space(set);
  hsize_t dims[2] = {0, 1};
  // A list is rank 1, N x cols is rank 2: any other shape would overrun `out` (or misread it).
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank == (cols > 1 ? 2 : 1)) H5Sget_simple_extent_dims(space, dims, nullptr);
  if (rank != (cols > 1 ? 2 : 1) || (cols > 1 && dims[1] != cols)) {
    H5Sclose(space);
    H5Dclose(set);
    throw std::runtime_error("HDF5: dataset " + name + " in '" + path + "' has not the shape N" +
                             (cols > 1 ? " x " + std::to_string(cols) : std::string()));
  }
  std::vector<T> out(dims[0] * cols);
  herr_t st = 0;
  if (!out.empty()) st = H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
  H5Sclose(space);
  H5Dclose(set);
  check(st, "read " + name, path);
  return out;
}
} // namespace

void Hdf5File::write(const std::string& name, const std::vector<double>& d) {
  make_groups(name);
  write_array(file_, path_, name, H5T_NATIVE_DOUBLE, d.data(), d.size(), 1);
}
void Hdf5File::write(const std::string& name, const std::vector<std::int64_t>& d) {
  make_groups(name);
  write_array(file_, path_, name, H5T_NATIVE_INT64, d.data(), d.size(), 1);
}
void Hdf5File::write(const std::string& name, const std::vector<std::int32_t>& d) {
  make_groups(name);
  write_array(file_, path_, name, H5T_NATIVE_INT32, d.data(), d.size(), 1);
}
void Hdf5File::write(const std::string& name, const std::vector<Vec3>& d) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double));
  make_groups(name);
  write_array(file_, path_, name, H5T_NATIVE_DOUBLE, d.data(), d.size(), 3);
}

bool Hdf5File::has(const std::string& name) const {
  return H5Lexists(file_, name.c_str(), H5P_DEFAULT) > 0;
}
bool Hdf5File::has_attribute(const std::string& name) const {
  return H5Aexists(file_, name.c_str()) > 0;
}
std::vector<double> Hdf5File::read_doubles(const std::string& name) const {
  return read_array<double>(file_, path_, name, H5T_NATIVE_DOUBLE, 1);
}
std::vector<std::int64_t> Hdf5File::read_int64(const std::string& name) const {
  return read_array<std::int64_t>(file_, path_, name, H5T_NATIVE_INT64, 1);
}
std::vector<std::int32_t> Hdf5File::read_int32(const std::string& name) const {
  return read_array<std::int32_t>(file_, path_, name, H5T_NATIVE_INT32, 1);
}
std::vector<Vec3> Hdf5File::read_vec3(const std::string& name) const {
  auto flat = read_array<double>(file_, path_, name, H5T_NATIVE_DOUBLE, 3);
  std::vector<Vec3> out(flat.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
  return out;
}

namespace {
void write_attr(hid_t file, const std::string& path, const std::string& name, hid_t type,
                const void* v) {
  const hid_t space = H5Screate(H5S_SCALAR);
  if (H5Aexists(file, name.c_str()) > 0) H5Adelete(file, name.c_str());
  const hid_t a = H5Acreate2(file, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t st = H5Awrite(a, type, v);
  H5Aclose(a);
  H5Sclose(space);
  check(st, "attribute " + name, path);
}
} // namespace

void Hdf5File::write_attribute(const std::string& name, double v) {
  write_attr(file_, path_, name, H5T_NATIVE_DOUBLE, &v);
}
void Hdf5File::write_attribute(const std::string& name, std::int64_t v) {
  write_attr(file_, path_, name, H5T_NATIVE_INT64, &v);
}
void Hdf5File::write_attribute(const std::string& name, const std::string& v) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, v.size() + 1);
  write_attr(file_, path_, name, type, v.c_str());
  H5Tclose(type);
}

double Hdf5File::read_attribute_double(const std::string& name) const {
  double v = 0;
  const hid_t a = H5Aopen(file_, name.c_str(), H5P_DEFAULT);
  if (a < 0) throw std::runtime_error("HDF5: no attribute " + name + " in '" + path_ + "'");
  H5Aread(a, H5T_NATIVE_DOUBLE, &v);
  H5Aclose(a);
  return v;
}
std::int64_t Hdf5File::read_attribute_int64(const std::string& name) const {
  std::int64_t v = 0;
  const hid_t a = H5Aopen(file_, name.c_str(), H5P_DEFAULT);
  if (a < 0) throw std::runtime_error("HDF5: no attribute " + name + " in '" + path_ + "'");
  H5Aread(a, H5T_NATIVE_INT64, &v);
  H5Aclose(a);
  return v;
}
std::string Hdf5File::read_attribute_string(const std::string& name) const {
  const hid_t a = H5Aopen(file_, name.c_str(), H5P_DEFAULT);
  if (a < 0) throw std::runtime_error("HDF5: no attribute " + name + " in '" + path_ + "'");
  const hid_t type = H5Aget_type(a);
  const std::size_t n = H5Tget_size(type);
  std::string s(n, '\0');
  H5Aread(a, type, s.data());
  H5Tclose(type);
  H5Aclose(a);
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

} // namespace airgrain
