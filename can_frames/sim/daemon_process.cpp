#include "can_frames/sim/daemon_process.hpp"

#include "can_frames/bus/bus.hpp"
#include "tools/process/child_exit.hpp"
#include "tools/process/spawn.hpp"

#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <thread>

namespace zenith::can::sim {

DaemonProcess::DaemonProcess(const std::string& daemon_path, bool virtual_time,
                             std::vector<std::string> extra_args) {
  char tmpl[] = "/tmp/zenith-canbus-test-XXXXXX";
  if (!::mkdtemp(tmpl)) throw BusError(std::string("mkdtemp: ") + std::strerror(errno));
  dir_ = tmpl;
  socket_ = dir_ + "/bus.sock";
  std::vector<std::string> args = {daemon_path, "--socket", socket_};
  if (virtual_time) args.push_back("--virtual-time");
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  // Not fork(): a test's or the bench's page tables copied and its pages write-protected for
  // each case (tools/process/spawn.hpp). Only stdio goes along: an inherited socket (the
  // parent's DDS ports) would be shared with the daemon and could swallow the parent's traffic.
  process::SpawnSpec spec;
  spec.program = daemon_path;
  spec.args.assign(args.begin() + 1, args.end());
  try {
    pid_ = process::spawn(spec);
  } catch (const std::system_error& e) {
    throw BusError(daemon_path + ": " + e.what());
  }
  // Ready when the socket accepts a connection: it comes up in about 5 ms, and each case
  // waits for it, so the look is taken every millisecond.
  for (int i = 0; i < 5000; ++i) {
    const int fd = ::socket(AF_UNIX, SOCK_SEQPACKET, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strncpy(addr.sun_path, socket_.c_str(), sizeof(addr.sun_path) - 1);
    const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0;
    ::close(fd);
    if (ok) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ::kill(pid_, SIGKILL);
  ::waitpid(pid_, nullptr, 0);
  throw BusError(daemon_path + " did not come up at " + socket_);
}

int DaemonProcess::poll_exit() {
  int status = 0;
  if (pid_ > 0 && ::waitpid(pid_, &status, WNOHANG) == pid_) {
    pid_ = -1;
    exit_status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  return exit_status_;
}

int DaemonProcess::wait_exit(int timeout_ms) {
  if (const int st = poll_exit(); st >= 0 || pid_ <= 0) return st;
  (void)process::wait_child_exit(pid_, std::chrono::milliseconds(timeout_ms));
  return poll_exit();
}

DaemonProcess::~DaemonProcess() {
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    if (wait_exit(3000) < 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

}  // namespace zenith::can::sim
