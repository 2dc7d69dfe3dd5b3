#include "core/checkpoint_files.h"

#include <algorithm>
#include <filesystem>

#include "core/hdf5_file.h"

namespace fs = std::filesystem;

namespace airgrain {

namespace {

bool is_checkpoint(const fs::path& p) {
  return p.filename().string().rfind("checkpoint_", 0) == 0 && p.extension() == ".h5";
}

} // namespace

std::string latest_checkpoint(const std::string& dir) {
  std::string best;
  if (!fs::is_directory(dir)) return best;
  for (const auto& e : fs::directory_iterator(dir))
    if (is_checkpoint(e.path()) &&
        (best.empty() || e.path().filename().string() > fs::path(best).filename().string()))
      best = e.path().string();
  return best;
}

void keep_latest_checkpoints(const std::string& dir, std::size_t keep) {
  std::vector<std::string> all;
  for (const auto& e : fs::directory_iterator(dir))
    if (is_checkpoint(e.path())) all.push_back(e.path());
  std::sort(all.begin(), all.end());
  for (std::size_t k = 0; k + keep < all.size(); ++k) fs::remove(all[k]);
}

std::vector<std::pair<double, std::string>>
snapshots_up_to(const std::string& dir, const std::string& prefix, double t_ck) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() == ".h5" && name.rfind(prefix, 0) == 0) names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  std::vector<std::pair<double, std::string>> kept;
  for (const auto& name : names) {
    double t;
    {
      Hdf5File f(dir + "/" + name, Hdf5File::Mode::read);
      t = f.read_attribute_double("time");
    }
    if (t <= t_ck * (1 + 1e-12) + 1e-300)
      kept.emplace_back(t, name);
    else
      fs::remove(dir + "/" + name);
  }
  return kept;
}

} // namespace airgrain
