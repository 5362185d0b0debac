// A zenith-canbus process of our own in a private temporary directory, ended (SIGTERM, then
// SIGKILL) with the object, or by the kernel (SIGTERM) when the thread that started it dies.
// For tests, benchmarks and tools that need a bus for themselves.
#pragma once

#include <sys/types.h>
#include <string>
#include <vector>

namespace zenith::can::sim {

class DaemonProcess {
 public:
  /// Starts `daemon_path` (the zenith-canbus binary) on a socket this makes, already listening:
  /// clients may connect at once (they wait until the daemon is up; if it dies first, they are
  /// refused). Throws BusError when the socket or the process cannot be made.
  DaemonProcess(const std::string& daemon_path, bool virtual_time,
                std::vector<std::string> extra_args = {});
  ~DaemonProcess();
  DaemonProcess(const DaemonProcess&) = delete;
  DaemonProcess& operator=(const DaemonProcess&) = delete;

  const std::string& socket_path() const { return socket_; }
  std::string uri() const { return "sim:" + socket_; }
  pid_t pid() const { return pid_; }
  /// Waits for the daemon to exit; returns its exit status, or -1 after timeout_ms.
  int wait_exit(int timeout_ms);
  /// Without waiting: its exit status as wait_exit gives it once it has exited, else -1. The
  /// status stays readable after.
  int poll_exit();

 private:
  std::string dir_, socket_;
  pid_t pid_ = -1;
  int exit_status_ = -1;
};

}  // namespace zenith::can::sim
