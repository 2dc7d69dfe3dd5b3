#pragma once
// Wall-clock accounting per phase (neighbour build, contacts, integration, output, ...) and per
// effect (DESIGN.md §4): every run reports the share of wall time each active effect took.
#include <chrono>
#include <string>
#include <vector>

namespace airgrain {

class TimerTable {
public:
  enum class Kind { phase, effect };
  struct Entry {
    std::string name;
    std::string description;
    Kind kind;
    double seconds = 0;
    long long calls = 0;
  };

  // Registers a timer and returns its handle. An effect that is not registered costs nothing.
  int add(const std::string& name, Kind kind, const std::string& description = "");
  int find(const std::string& name) const; // -1 when absent
  void add_time(int handle, double seconds) {
    entries_[handle].seconds += seconds;
    ++entries_[handle].calls;
  }
  const std::vector<Entry>& entries() const { return entries_; }
  std::vector<Entry>& entries() { return entries_; }
  void reset_times();

  // Adds the seconds since construction to `handle` when destroyed.
  class Scope {
  public:
    Scope(TimerTable& t, int handle)
        : table_(t), handle_(handle), start_(std::chrono::steady_clock::now()) {}
    ~Scope() {
      if (handle_ >= 0)
        table_.add_time(
            handle_,
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
    }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

  private:
    TimerTable& table_;
    int handle_;
    std::chrono::steady_clock::time_point start_;
  };
  Scope scope(int handle) { return Scope(*this, handle); }

  // A text table: name, seconds, share of `wall_seconds`.
  std::string report(double wall_seconds) const;

private:
  std::vector<Entry> entries_;
};

// Monotonic stopwatch.
class Stopwatch {
public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  void restart() { start_ = std::chrono::steady_clock::now(); }

private:
  std::chrono::steady_clock::time_point start_;
};

} // namespace airgrain
