// Test fixture: a real zenith-canbus process in a private temporary directory, ended (SIGTERM,
// then SIGKILL) when the fixture goes.
#pragma once

#include <sys/types.h>
#include <string>
#include <vector>

namespace zenith::can::sim::test {

class DaemonProcess {
 public:
  explicit DaemonProcess(bool virtual_time, std::vector<std::string> extra_args = {});
  ~DaemonProcess();
  DaemonProcess(const DaemonProcess&) = delete;
  DaemonProcess& operator=(const DaemonProcess&) = delete;

  const std::string& socket_path() const { return socket_; }
  std::string uri() const { return "sim:" + socket_; }
  pid_t pid() const { return pid_; }
  /// Waits for the daemon to exit; returns its exit status, or -1 after timeout_ms.
  int wait_exit(int timeout_ms);

 private:
  std::string dir_, socket_;
  pid_t pid_ = -1;
};

}  // namespace zenith::can::sim::test
