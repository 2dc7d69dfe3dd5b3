#include "core/run_directory.h"

#include "core/input_error.h"

#include <cstdio>
#include <fcntl.h>
#include <filesystem>
#include <stdexcept>
#include <unistd.h>

namespace fs = std::filesystem;

namespace airgrain {

void RunDirectory::check_usable(const std::string& path, Policy policy) {
  if (path.empty()) throw InputError("command line", "--output", "(empty)", "a directory path");
  const bool exists = fs::exists(path);
  if (policy == Policy::fresh && exists)
    throw InputError("command line", "--output", path,
                     "a directory that does not exist yet (or pass --overwrite to replace it)");
  if (policy == Policy::overwrite && exists && !fs::is_directory(path))
    throw InputError("command line", "--output", path, "a directory (this is a file)");
  if (policy == Policy::restart && !fs::is_directory(path))
    throw InputError("command line", "--restart", path, "an existing run directory");
}

RunDirectory::RunDirectory(const std::string& path, Policy policy) : path_(path) {
  check_usable(path, policy);
  if (policy == Policy::overwrite && fs::exists(path)) {
    for (const auto& e : fs::directory_iterator(path)) fs::remove_all(e.path());
  }
  fs::create_directories(path);
}

std::string RunDirectory::subdirectory(const std::string& name) const {
  const std::string p = file(name);
  fs::create_directories(p);
  return p;
}

namespace {
void fsync_path(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}
} // namespace

void commit_file_atomically(const std::string& tmp, const std::string& path) {
  fsync_path(tmp);
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec)
    throw std::runtime_error("cannot rename '" + tmp + "' to '" + path + "': " + ec.message());
}

void write_file_atomically(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write '" + tmp + "'");
  const std::size_t n = std::fwrite(content.data(), 1, content.size(), f);
  std::fflush(f);
  ::fsync(fileno(f));
  std::fclose(f);
  if (n != content.size()) throw std::runtime_error("short write to '" + tmp + "'");
  commit_file_atomically(tmp, path);
}

} // namespace airgrain
