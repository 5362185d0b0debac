// Locking a process's memory (mlockall), for every Zenith process that runs in real time: the
// controller's loop, the plant and the built-in bus daemon. A page fault under memory pressure
// stalls a process for milliseconds; a lock that the machine refuses is reported, not fatal.
#pragma once

#include <string>

namespace zenith::process {

struct MemoryLock {
  bool locked = false;    ///< mlockall succeeded and the kernel shows locked memory
  bool on_fault = false;  ///< with MCL_ONFAULT: pages lock as they are first touched
  std::string refusal;    ///< why not, when !locked, e.g. "mlockall: Cannot allocate memory ..."
};

/// mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT), or without MCL_ONFAULT on kernels before
/// 4.4 (EINVAL). MCL_ONFAULT locks pages as they are touched instead of populating every mapping
/// at once. A call that reports success while /proc/self/status shows VmLck 0 kB is a refusal
/// (AddressSanitizer intercepts mlockall and does nothing).
MemoryLock lock_process_memory();

/// lock_process_memory() for a program's --lock-memory: a refusal is a warning on stderr
/// ("PROGRAM: warning: memory lock refused: ..."), success a line unless `quiet`.
MemoryLock lock_process_memory_or_warn(const char* program, bool quiet = false);

/// "Operation not permitted (EPERM)": thread-safe, unlike strerror.
std::string errno_text(int err);

}  // namespace zenith::process
