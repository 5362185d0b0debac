// The operating system's latency floor beside a real-time case: cyclictest with the
// controller's interval, SCHED_FIFO priority, CPUs and duration, started as a child of the bench,
// and its --json results read back as latency figures (samples, quantiles from the histogram,
// overflows).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace zenith::bench {

struct OsFloorOptions {
  int interval_us = 10000;
  int priority = 0;                  ///< SCHED_FIFO priority 1..99; 0: SCHED_OTHER (normal policy)
  std::vector<int> cpus;             ///< empty: any
  double duration_s = 10;            ///< rounded up to whole seconds (cyclictest's -D), at least 1
  std::filesystem::path json_path;   ///< where cyclictest writes --json
  std::filesystem::path stderr_log;  ///< cyclictest's stdout and stderr
  std::string cyclictest = "cyclictest";  ///< a name looked up in PATH, or a path
};

/// The argument vector for cyclictest (without argv[0]); never goes through a shell.
/// Throws std::invalid_argument for an interval <= 0, a priority outside 0..99, a duration that
/// is not > 0, a negative CPU or an empty json_path.
std::vector<std::string> cyclictest_args(const OsFloorOptions& options);

struct OsFloor {
  std::uint64_t samples = 0;  ///< cyclictest's cycles, overflows included
  double min_us = 0, p50_us = 0, p99_us = 0, p999_us = 0, max_us = 0, mean_us = 0;
  std::uint64_t overflows = 0;  ///< samples beyond the histogram's range (>= 100 ms)
  std::vector<std::pair<int, std::uint64_t>> histogram_us;  ///< latency µs -> count, ascending
  int cpu = -1;  ///< the CPU the measurement thread ran on (cyclictest's "cpu"), -1 unknown
};

/// Reads cyclictest's --json output (thread "0"). Quantiles are the smallest histogram latency
/// whose cumulative count reaches q·samples; one that falls among the overflows is max_us (the
/// "max" field, which is exact even beyond the histogram). Throws std::runtime_error naming the
/// file and what is wrong: missing file, not JSON, no thread 0, empty histogram (no samples).
OsFloor parse_cyclictest_json(const std::filesystem::path& path);

/// cyclictest running as a child of the bench: argument vector, stdout and stderr into
/// options.stderr_log, only stdio inherited, SIGTERM to it when the bench dies (parent-death
/// signal; note that this follows the thread that started it). It runs for options.duration_s
/// (rounded up) and writes its JSON when it ends by itself or on SIGINT.
class OsFloorRun {
 public:
  /// Throws std::runtime_error when the cyclictest binary is not found ("cyclictest not found
  /// (Debian package rt-tests; tools/setup installs it)") or fork fails, std::invalid_argument
  /// for bad options (cyclictest_args). Removes a stale json_path first.
  explicit OsFloorRun(OsFloorOptions options);
  ~OsFloorRun() { stop(); }
  OsFloorRun(const OsFloorRun&) = delete;
  OsFloorRun& operator=(const OsFloorRun&) = delete;

  /// True once cyclictest has exited (within `timeout`).
  bool wait(std::chrono::milliseconds timeout);
  /// SIGINT (cyclictest then writes its results), SIGKILL when it has not exited after 3 s.
  void stop();
  /// True once it has exited (reaped).
  bool exited();
  /// The wait status once exited, else -1.
  int wait_status() const { return status_; }
  pid_t pid() const { return pid_; }
  const OsFloorOptions& options() const { return options_; }

  /// After it has exited: the parsed JSON. Throws std::runtime_error while it runs, and when it
  /// failed (exit status or signal, with the first lines of its log, e.g. "Unable to change
  /// scheduling policy!" without the privileges) or its JSON is unusable.
  OsFloor result();

 private:
  OsFloorOptions options_;
  pid_t pid_ = -1;
  int status_ = -1;
};

}  // namespace zenith::bench
