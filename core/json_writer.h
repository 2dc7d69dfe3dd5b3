#pragma once
// A small streaming JSON writer for run.json manifests (no external dependency).
#include <string>
#include <vector>

namespace airgrain {

class JsonWriter {
public:
  JsonWriter& begin_object(const std::string& key = "");
  JsonWriter& end_object();
  JsonWriter& begin_array(const std::string& key = "");
  JsonWriter& end_array();
  JsonWriter& value(const std::string& key, const std::string& v);
  JsonWriter& value(const std::string& key, const char* v) { return value(key, std::string(v)); }
  JsonWriter& value(const std::string& key, double v);
  JsonWriter& value(const std::string& key, long long v);
  JsonWriter& value(const std::string& key, int v) { return value(key, static_cast<long long>(v)); }
  JsonWriter& value(const std::string& key, bool v);
  // Inserts already-valid JSON text (e.g. deal.II's parameter JSON).
  JsonWriter& raw(const std::string& key, const std::string& json);
  const std::string& str() const { return out_; }

  static std::string escape(const std::string& s);

private:
  void prefix(const std::string& key);
  std::string out_;
  std::vector<bool> first_;
};

} // namespace airgrain
