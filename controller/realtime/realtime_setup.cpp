#include "controller/realtime/realtime_setup.hpp"

#include <alloca.h>
#include <fmt/format.h>
#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string_view>

#include "tools/process/memory_lock.hpp"

namespace zenith::ctl {
namespace {

constexpr std::size_t kKiB = 1024;
constexpr std::size_t kMiB = 1024 * kKiB;
// Left untouched below the stack prefault for the frames of later calls (and the guard page).
constexpr std::size_t kStackMarginBytes = 64 * kKiB;

using process::errno_text;

std::string format_bytes(std::size_t bytes) {
  if (bytes >= kMiB && bytes % kMiB == 0) return fmt::format("{} MiB", bytes / kMiB);
  if (bytes >= kKiB && bytes % kKiB == 0) return fmt::format("{} KiB", bytes / kKiB);
  return fmt::format("{} B", bytes);
}

// The soft limit: "unlimited", a count, or with in_bytes "64 KiB".
std::string format_limit(int resource, bool in_bytes = false) {
  rlimit limit{};
  if (getrlimit(resource, &limit) != 0) return "unknown";
  if (limit.rlim_cur == RLIM_INFINITY) return "unlimited";
  return in_bytes ? format_bytes(limit.rlim_cur) : fmt::format("{}", limit.rlim_cur);
}

std::vector<int> cpus_of(const cpu_set_t& set) {
  std::vector<int> cpus;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (CPU_ISSET(cpu, &set)) cpus.push_back(cpu);
  }
  return cpus;
}

// The process's allowed set: the main thread's affinity (taskset, systemd's CPUAffinity=, the
// cpuset), which the calling thread may already have narrowed for itself.
std::vector<int> process_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(getpid(), sizeof set, &set) != 0) return {};
  return cpus_of(set);
}

std::vector<int> thread_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (pthread_getaffinity_np(pthread_self(), sizeof set, &set) != 0) return {};
  return cpus_of(set);
}

// Bytes of the calling thread's stack below the current frame, if glibc can tell.
std::optional<std::size_t> stack_room_bytes() {
  pthread_attr_t attr;
  if (pthread_getattr_np(pthread_self(), &attr) != 0) return std::nullopt;
  void* stack_low = nullptr;
  std::size_t stack_size = 0;
  const int rc = pthread_attr_getstack(&attr, &stack_low, &stack_size);
  pthread_attr_destroy(&attr);
  if (rc != 0) return std::nullopt;
  // The frame address, not a local's: under ASan a local may live on a fake stack.
  const auto here = reinterpret_cast<std::uintptr_t>(__builtin_frame_address(0));
  const auto low = reinterpret_cast<std::uintptr_t>(stack_low);
  return here > low ? here - low : 0;
}

// alloca, not a fixed array: the size is the caller's, and a dynamic alloca stays on the real
// stack under ASan (fixed arrays may move to its fake stack). noinline so that the block is
// released on return; volatile so that the writes are not optimised away.
[[gnu::noinline]] void touch_stack(std::size_t bytes, std::size_t page_bytes) {
  if (bytes == 0) return;
  auto* block = static_cast<volatile unsigned char*>(alloca(bytes));
  for (std::size_t i = 0; i < bytes; i += page_bytes) block[i] = 0;
  block[bytes - 1] = 0;
}

[[gnu::noinline]] bool touch_heap(std::size_t bytes, std::size_t page_bytes) {
  if (bytes == 0) return true;
  auto* block = static_cast<volatile unsigned char*>(std::malloc(bytes));
  if (block == nullptr) return false;
  for (std::size_t i = 0; i < bytes; i += page_bytes) block[i] = 0;
  block[bytes - 1] = 0;
  std::free(const_cast<unsigned char*>(block));
  return true;
}

void apply_affinity(const std::vector<int>& cpus, RealtimeReport& report) {
  if (cpus.empty()) return;
  const std::vector<int> allowed = process_cpus();
  std::vector<int> missing;
  for (int cpu : cpus) {
    if (!std::binary_search(allowed.begin(), allowed.end(), cpu)) missing.push_back(cpu);
  }
  if (!missing.empty()) {
    report.warnings.push_back(fmt::format(
        "CPUs {} refused: {} not in the process's allowed CPUs {} (the machine has {}); "
        "affinity left at {}",
        format_cpu_list(cpus), format_cpu_list(missing), format_cpu_list(allowed),
        sysconf(_SC_NPROCESSORS_CONF), format_cpu_list(thread_cpus())));
    return;
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  for (int cpu : cpus) CPU_SET(cpu, &set);
  if (const int rc = pthread_setaffinity_np(pthread_self(), sizeof set, &set); rc != 0) {
    report.warnings.push_back(fmt::format("CPUs {} refused: pthread_setaffinity_np: {}",
                                          format_cpu_list(cpus), errno_text(rc)));
    return;
  }
  // The kernel intersects with the cpuset; "applied" means exactly as requested.
  const std::vector<int> now = thread_cpus();
  if (now != cpus) {
    report.warnings.push_back(fmt::format("CPUs {} requested, but the thread now runs on {}",
                                          format_cpu_list(cpus), format_cpu_list(now)));
    return;
  }
  report.affinity_applied = true;
}

void lock_memory(RealtimeReport& report) {
  const process::MemoryLock lock = process::lock_process_memory();
  if (!lock.locked) {
    report.warnings.push_back("memory lock refused: " + lock.refusal);
    return;
  }
  report.memory_locked = true;
  report.lock_on_fault = lock.on_fault;
}

void prefault(const RealtimeRequest& request, RealtimeReport& report) {
  // Freed memory stays mapped and large blocks come from the (prefaulted) arena, not from fresh
  // mmaps that would fault in the loop. mallopt returns 1 on success.
  const bool trim_kept = mallopt(M_TRIM_THRESHOLD, -1) == 1;
  const bool mmap_off = mallopt(M_MMAP_MAX, 0) == 1;
  if (!trim_kept || !mmap_off) {
    report.warnings.push_back(
        "mallopt(M_TRIM_THRESHOLD, M_MMAP_MAX) refused: the allocator is not glibc's "
        "(AddressSanitizer's allocator ignores it), so freed memory may go back to the kernel");
  }
  const auto page_bytes = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));

  if (touch_heap(request.prefault_heap_bytes, page_bytes)) {
    report.heap_prefaulted_bytes = request.prefault_heap_bytes;
  } else {
    report.warnings.push_back(fmt::format("heap prefault refused: malloc of {} failed",
                                          format_bytes(request.prefault_heap_bytes)));
  }

  std::size_t stack_bytes = request.prefault_stack_bytes;
  if (const std::optional<std::size_t> room = stack_room_bytes()) {
    const std::size_t usable = *room > kStackMarginBytes ? *room - kStackMarginBytes : 0;
    if (stack_bytes > usable) {
      report.warnings.push_back(
          fmt::format("stack prefault cut from {} to {}: the thread's stack has {} left",
                      format_bytes(stack_bytes), format_bytes(usable), format_bytes(*room)));
      stack_bytes = usable;
    }
  }
  touch_stack(stack_bytes, page_bytes);
  report.stack_prefaulted_bytes = stack_bytes;
}

void apply_priority(int priority, RealtimeReport& report) {
  if (priority == 0) return;
  const int lowest = sched_get_priority_min(SCHED_FIFO);
  const int highest = sched_get_priority_max(SCHED_FIFO);
  if (priority < lowest || priority > highest) {
    report.warnings.push_back(
        fmt::format("SCHED_FIFO {} refused: the priority must be {}..{} (0 leaves the policy)",
                    priority, lowest, highest));
    return;
  }
  sched_param param{};
  param.sched_priority = priority;
  if (const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param); rc != 0) {
    std::string reason = errno_text(rc);
    if (rc == EPERM) {
      reason += fmt::format(
          "; it needs CAP_SYS_NICE or RLIMIT_RTPRIO >= {} (RLIMIT_RTPRIO is {}), and RT runtime "
          "in the thread's cgroup",
          priority, format_limit(RLIMIT_RTPRIO));
    }
    report.warnings.push_back(fmt::format("SCHED_FIFO {} refused: {}", priority, reason));
    return;
  }
  report.priority_applied = true;
}

std::string_view policy_name(int policy) {
  switch (policy) {
    case SCHED_OTHER:
      return "SCHED_OTHER";
    case SCHED_FIFO:
      return "SCHED_FIFO";
    case SCHED_RR:
      return "SCHED_RR";
    case SCHED_BATCH:
      return "SCHED_BATCH";
    case SCHED_IDLE:
      return "SCHED_IDLE";
    default:
      return "unknown policy";
  }
}

}  // namespace

std::string format_cpu_list(const std::vector<int>& cpus) {
  std::vector<int> sorted = cpus;
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  std::string out;
  for (std::size_t i = 0; i < sorted.size();) {
    std::size_t j = i;
    while (j + 1 < sorted.size() && sorted[j + 1] == sorted[j] + 1) ++j;
    if (!out.empty()) out += ',';
    out += j == i ? fmt::format("{}", sorted[i]) : fmt::format("{}-{}", sorted[i], sorted[j]);
    i = j + 1;
  }
  return out.empty() ? "none" : out;
}

std::string RealtimeReport::summary() const {
  const auto outcome = [](bool applied) { return applied ? "applied" : "refused"; };
  std::string out = rt_priority == 0
                        ? std::string("priority: unchanged")
                        : fmt::format("SCHED_FIFO {}: {}", rt_priority, outcome(priority_applied));
  out += cpus.empty()
             ? "; CPUs: unchanged"
             : fmt::format("; CPUs {}: {}", format_cpu_list(cpus), outcome(affinity_applied));
  if (!lock_requested) return out + "; memory: not locked";
  out += memory_locked ? (lock_on_fault ? "; memory: locked on fault" : "; memory: locked")
                       : "; memory: lock refused";
  return out + fmt::format(", {} stack and {} heap prefaulted",
                           format_bytes(stack_prefaulted_bytes),
                           format_bytes(heap_prefaulted_bytes));
}

RealtimeReport apply_realtime(const RealtimeRequest& request) {
  RealtimeReport report;
  report.rt_priority = request.rt_priority;
  report.cpus = request.cpus;
  std::sort(report.cpus.begin(), report.cpus.end());
  report.cpus.erase(std::unique(report.cpus.begin(), report.cpus.end()), report.cpus.end());
  report.lock_requested = request.lock_memory;

  // Affinity first so that the prefault's pages come from the loop CPU's NUMA node; priority
  // last so that the slow prefault does not run as SCHED_FIFO on a two-core machine.
  apply_affinity(report.cpus, report);
  if (request.lock_memory) {
    lock_memory(report);
    prefault(request, report);
  }
  apply_priority(request.rt_priority, report);
  return report;
}

std::string describe_current_thread() {
  const pid_t tid = gettid();
  int policy = SCHED_OTHER;
  sched_param param{};
  std::string scheduling;
  if (pthread_getschedparam(pthread_self(), &policy, &param) != 0) {
    scheduling = "policy unknown";
  } else if (policy == SCHED_FIFO || policy == SCHED_RR) {
    scheduling = fmt::format("{} {}", policy_name(policy), param.sched_priority);
  } else {
    errno = 0;
    const int nice = getpriority(PRIO_PROCESS, static_cast<id_t>(tid));  // per thread on Linux
    scheduling = errno == 0 ? fmt::format("{} (nice {})", policy_name(policy), nice)
                            : std::string(policy_name(policy));
  }
  return fmt::format("tid {}: {}, CPUs {}", tid, scheduling, format_cpu_list(thread_cpus()));
}

}  // namespace zenith::ctl
