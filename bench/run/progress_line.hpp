// How far a long case has come, on the console every `period` of wall time: a day in virtual
// time takes a quarter of an hour or more, and says so while it runs.
#pragma once

#include <fmt/format.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace zenith::bench {

class ProgressLine {
 public:
  ProgressLine(std::string name, double duration_s, std::chrono::steady_clock::duration period)
      : name_(std::move(name)), duration_s_(duration_s), period_(period) {}

  /// Prints "zenith-bench: <case>: 3600 s of 86400 s of case time after 40 s (90x)" when a
  /// period has passed since the start or the last line.
  void report(std::int64_t case_ns) {
    const auto wall = std::chrono::steady_clock::now();
    if (wall - last_ < period_) return;
    last_ = wall;
    const double case_s = static_cast<double>(case_ns) * 1e-9;
    const double wall_s = std::chrono::duration<double>(wall - started_).count();
    fmt::print(stderr,
               "zenith-bench: {}: {:.0f} s of {:.0f} s of case time after {:.0f} s ({:.0f}x)\n",
               name_, case_s, duration_s_, wall_s, case_s / wall_s);
  }

 private:
  std::string name_;
  double duration_s_;
  std::chrono::steady_clock::duration period_;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_ = started_;
};

}  // namespace zenith::bench
