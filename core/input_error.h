#pragma once
// Bad input: names the file, the entry, the value and what is allowed. Executables turn it into
// exit code 2 before anything is written.
#include <stdexcept>
#include <string>

namespace airgrain {

class InputError : public std::runtime_error {
public:
  InputError(std::string file, std::string entry, std::string value, std::string allowed)
      : std::runtime_error(compose(file, entry, value, allowed)), file_(std::move(file)),
        entry_(std::move(entry)), value_(std::move(value)), allowed_(std::move(allowed)) {}

  // A message already naming entry, value and pattern (as deal.II's parser writes them).
  static InputError from_message(std::string file, std::string message) {
    InputError e(file, "", "", "");
    e.message_ = "bad input in '" + file + "': " + message;
    return e;
  }
  const char* what() const noexcept override {
    return message_.empty() ? std::runtime_error::what() : message_.c_str();
  }

  const std::string& file() const { return file_; }
  const std::string& entry() const { return entry_; }
  const std::string& value() const { return value_; }
  const std::string& allowed() const { return allowed_; }

private:
  static std::string compose(const std::string& file, const std::string& entry,
                             const std::string& value, const std::string& allowed) {
    std::string m = "bad input";
    if (!file.empty()) m += " in '" + file + "'";
    if (!entry.empty()) m += ": entry '" + entry + "'";
    m += " has value '" + value + "'";
    if (!allowed.empty()) m += "; allowed: " + allowed;
    return m;
  }
  std::string file_, entry_, value_, allowed_, message_;
};

} // namespace airgrain
