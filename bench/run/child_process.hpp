// A child process of the bench: started from an argument vector (never a shell) with only stdio
// inherited and its stderr in a log file; it gets SIGTERM when the bench dies (parent-death
// signal), and SIGTERM, then SIGKILL after a grace period, when the object goes.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace zenith::bench {

/// A wait status in words: "exit status 3", "signal 11 (SIGSEGV)".
std::string describe_wait_status(int status);

/// The last `lines` lines of a log file, each cut to `max_chars` characters, for an error
/// message: a child's last words. Empty when the file is missing or empty.
std::string log_tail(const std::filesystem::path& path, int lines = 5, std::size_t max_chars = 200);

class ChildProcess {
 public:
  /// Throws std::runtime_error when fork fails; an exec failure shows as exit status 127.
  /// `stderr_log` empty: the child writes to the bench's stderr. `env`: NAME=VALUE entries
  /// added to the bench's environment.
  ChildProcess(const std::string& path, const std::vector<std::string>& args,
               const std::filesystem::path& stderr_log, bool append_log = false,
               const std::vector<std::string>& env = {});
  ~ChildProcess() { stop(); }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// True once the process has exited (reaped).
  bool exited();
  /// Waits (wall time, at most `timeout`) until it has exited; true when it has.
  bool wait_exited(std::chrono::milliseconds timeout);
  /// The wait status once exited(), else -1.
  int wait_status() const { return status_; }
  void signal(int sig);
  /// SIGTERM (unless signal() sent it already), then SIGKILL when it has not exited after
  /// `grace`. A second SIGTERM would end a Zenith process at once (tools/process/stop_signal.hpp),
  /// in the middle of the shutdown the first one asked for: its end summary unwritten.
  void stop(std::chrono::milliseconds grace = std::chrono::seconds(5));
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int status_ = -1;
  bool terminated_ = false;  ///< SIGTERM sent
};

}  // namespace zenith::bench
