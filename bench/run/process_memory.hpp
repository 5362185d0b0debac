// A process's memory as the kernel reports it (/proc/PID/status): what a soak run compares at
// the start and the end of a case to see whether a process grows.
#pragma once

#include <sys/types.h>

#include <cstdint>

namespace zenith::bench {

struct ProcessMemory {
  std::int64_t rss_kib = -1;   ///< VmRSS: resident now; -1 when unknown (process gone)
  std::int64_t peak_kib = -1;  ///< VmHWM: the most it was resident
};

/// Of `pid` (0: this process).
ProcessMemory process_memory(pid_t pid);

/// A process's memory at the three instants of a case: when it had joined, once warmed up
/// (the first minute of case time, or a tenth of a shorter case), and at the end.
struct MemoryTrace {
  ProcessMemory start, warm, end;
};

}  // namespace zenith::bench
