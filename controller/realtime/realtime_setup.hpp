// Real-time set-up of the controller's 10 ms loop thread: SCHED_FIFO priority, CPU affinity,
// locked and prefaulted memory. Called once by the loop thread itself before its first cycle.
// Every refusal (missing privilege, CPU not available, memory limit) becomes a warning with the
// reason and the loop runs without it: a bench on a laptop must still work, only less exactly.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace zenith::ctl {

struct RealtimeRequest {
  int rt_priority = 0;    ///< SCHED_FIFO priority 1..99 for the calling thread; 0: leave the policy
  std::vector<int> cpus;  ///< CPU affinity of the calling thread; empty: leave it
  /// mlockall(MCL_CURRENT | MCL_FUTURE [| MCL_ONFAULT]) for the whole process, then prefault
  /// the calling thread's stack and heap arena.
  bool lock_memory = false;
  std::size_t prefault_stack_bytes = 512 * 1024;
  std::size_t prefault_heap_bytes = 8 * 1024 * 1024;
};

/// What apply_realtime applied and what it refused; each refusal is a warning with its reason.
struct RealtimeReport {
  int rt_priority = 0;    ///< as requested
  std::vector<int> cpus;  ///< as requested, sorted, without duplicates
  bool lock_requested = false;

  bool priority_applied = false;
  bool affinity_applied = false;  ///< the thread's affinity is now exactly `cpus`
  bool memory_locked = false;     ///< mlockall succeeded and the kernel shows locked memory
  bool lock_on_fault = false;     ///< locked with MCL_ONFAULT (pages lock when first touched)
  std::size_t stack_prefaulted_bytes = 0;
  std::size_t heap_prefaulted_bytes = 0;
  std::vector<std::string> warnings;

  /// One line, e.g. "SCHED_FIFO 80: applied; CPUs 1: applied; memory: locked on fault,
  /// 512 KiB stack and 8 MiB heap prefaulted".
  std::string summary() const;
};

/// Applies the request to the calling thread (memory locking is process-wide), in the order
/// affinity, memory, priority. Never throws for refusals (only std::bad_alloc could escape).
///
/// - rt_priority outside 1..99 is refused without a system call.
/// - cpus: all of them must be in the process's allowed set (the main thread's affinity, as set
///   by taskset or systemd's CPUAffinity=), otherwise nothing is changed and the warning names
///   the missing CPUs: a partial placement would silently put the loop where it was not meant.
/// - lock_memory: MCL_ONFAULT is tried first (Linux >= 4.4) and dropped on EINVAL. With it the
///   kernel locks pages as they are first touched instead of populating every mapping at once
///   (every thread's whole stack, every reserved arena); the prefault then touches what the
///   loop needs. An mlockall that reports success while the kernel shows no locked memory
///   (AddressSanitizer intercepts mlockall and does nothing) is a refusal. The heap and stack
///   are prefaulted even when the lock is refused: on a machine without swap the touched pages
///   stay resident anyway.
RealtimeReport apply_realtime(const RealtimeRequest& request);

/// The calling thread's id, policy, priority and affinity, e.g.
/// "tid 4242: SCHED_FIFO 80, CPUs 1" or "tid 4241: SCHED_OTHER (nice 0), CPUs 0-1".
std::string describe_current_thread();

/// "0-1,4" for {0, 1, 4}; the kernel's cpulist format.
std::string format_cpu_list(const std::vector<int>& cpus);

}  // namespace zenith::ctl
