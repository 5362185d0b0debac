#include "can_frames/sim/daemon_process.hpp"

#include "can_frames/bus/bus.hpp"
#include "can_frames/sim/wire_protocol.hpp"
#include "tools/process/child_exit.hpp"
#include "tools/process/spawn.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>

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
  // The socket is ours, bound and listening before the daemon starts, and handed to it: a
  // client may connect at once and waits in the backlog until the daemon is up (about 8 ms of
  // exec and set-up, which a case's plant and controller now spend starting beside it).
  const int listen_fd = listen_on_socket_path(socket_, false);
  if (listen_fd < 0) {
    const int e = errno;
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
    throw BusError(fmt::format("cannot listen on {}: {}", socket_, std::strerror(e)));
  }
  args.push_back("--listen-fd");
  args.push_back("3");  // where spawn puts pass_fd
  // Not fork(): a test's or the bench's page tables copied and its pages write-protected for
  // each case (tools/process/spawn.hpp). Only stdio and the socket go along: another inherited
  // socket (the parent's DDS ports) would be shared with the daemon and could swallow the
  // parent's traffic.
  process::SpawnSpec spec;
  spec.program = daemon_path;
  spec.args.assign(args.begin() + 1, args.end());
  spec.pass_fd = listen_fd;
  try {
    pid_ = process::spawn(spec);
  } catch (const std::system_error& e) {
    ::close(listen_fd);
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
    throw BusError(daemon_path + ": " + e.what());
  }
  ::close(listen_fd);  // the daemon's now: if it dies, connections waiting on it are refused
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
