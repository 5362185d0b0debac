// Waiting for a child process to end, woken by the exit itself rather than by a polling period:
// the bench ends three processes per case, and each 2-5 ms poll added up to a case's end.
#pragma once

#include <sys/types.h>

#include <chrono>

namespace zenith::process {

/// Waits until the child `pid` has ended or `timeout` has passed; true if it has ended. The
/// child is not reaped: waitpid(pid, WNOHANG) then returns it at once. A pidfd (Linux 5.3)
/// wakes at the exit; without one, it looks every millisecond.
bool wait_child_exit(pid_t pid, std::chrono::milliseconds timeout) noexcept;

}  // namespace zenith::process
