#include "tools/process/child_exit.hpp"

#include <poll.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <thread>

namespace zenith::process {
namespace {

bool ended(pid_t pid) noexcept {
  siginfo_t info{};
  // WNOWAIT: looked at, left for the caller to reap. Not a child (reaped already): nothing to
  // wait for.
  if (::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) != 0)
    return errno == ECHILD;
  return info.si_pid == pid;
}

}  // namespace

bool wait_child_exit(pid_t pid, std::chrono::milliseconds timeout) noexcept {
  if (pid <= 0) return true;
  if (ended(pid)) return true;
  const int fd = static_cast<int>(::syscall(SYS_pidfd_open, pid, 0));
  if (fd >= 0) {
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(timeout.count()));
    ::close(fd);
    return ready > 0 || ended(pid);
  }
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!ended(pid)) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

}  // namespace zenith::process
