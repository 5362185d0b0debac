// apply_realtime changes the calling thread, and mlockall the whole process: the tests run it in
// a std::thread (priority, affinity) or in a forked child (memory locking, dropped
// capabilities) so that the test process itself stays an ordinary SCHED_OTHER process.
#include "controller/realtime/realtime_setup.hpp"

#include <gtest/gtest.h>
#include <linux/capability.h>
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <functional>
#include <string>
#include <thread>

namespace zenith::ctl {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAsan = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAsan = true;
#else
constexpr bool kAsan = false;
#endif
#else
constexpr bool kAsan = false;
#endif

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string all_warnings(const RealtimeReport& r) {
  std::string out;
  for (const std::string& w : r.warnings) out += w + "\n";
  return out;
}

cpu_set_t thread_affinity() {
  cpu_set_t set;
  CPU_ZERO(&set);
  EXPECT_EQ(sched_getaffinity(0, sizeof set, &set), 0);  // 0: the calling thread
  return set;
}

int first_allowed_cpu() {
  const cpu_set_t set = thread_affinity();
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (CPU_ISSET(cpu, &set)) return cpu;
  }
  return -1;
}

// Runs fn on a fresh thread, so that what apply_realtime changes dies with it.
template <class F>
void in_thread(F fn) {
  std::thread t(fn);
  t.join();
}

// Runs fn in a forked child and returns its exit status; -1 if it died or hung (killed after
// timeout). The child reports failures on stderr and leaves with _exit (no LeakSanitizer run).
int in_child(const std::function<int()>& fn,
             std::chrono::seconds timeout = std::chrono::seconds(30)) {
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    alarm(static_cast<unsigned>(timeout.count()) + 5);  // in case the parent is gone
    const int status = fn();
    std::fflush(nullptr);
    _exit(status);
  }
  const auto give_up = std::chrono::steady_clock::now() + timeout;
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > give_up) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      ADD_FAILURE() << "child timed out";
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (WIFSIGNALED(status)) ADD_FAILURE() << "child died of signal " << WTERMSIG(status);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Child-side check: prints what failed and the report.
int child_check(bool ok, const char* what, const RealtimeReport& r) {
  if (ok) return 0;
  std::fprintf(stderr, "child: %s failed\n  summary: %s\n  warnings:\n%s", what,
               r.summary().c_str(), all_warnings(r).c_str());
  return 1;
}

// Drops a capability from this thread's effective and permitted sets, as a non-root service
// would run. Capabilities are per thread: call it in a single-threaded child only.
bool drop_capability(unsigned capability) {
  __user_cap_header_struct header{};
  header.version = _LINUX_CAPABILITY_VERSION_3;
  header.pid = 0;
  __user_cap_data_struct data[2]{};
  if (syscall(SYS_capget, &header, data) != 0) return false;
  const std::uint32_t bit = 1u << (capability % 32);
  data[capability / 32].effective &= ~bit;
  data[capability / 32].permitted &= ~bit;
  return syscall(SYS_capset, &header, data) == 0;
}

bool set_limit(int resource, rlim_t value) {
  const rlimit limit{value, value};
  return setrlimit(resource, &limit) == 0;
}

long locked_kib() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmLck:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

TEST(RealtimeSetup, EmptyRequestAppliesNothingAndWarnsNothing) {
  const std::string before = describe_current_thread();
  const RealtimeReport r = apply_realtime({});
  EXPECT_FALSE(r.priority_applied);
  EXPECT_FALSE(r.affinity_applied);
  EXPECT_FALSE(r.memory_locked);
  EXPECT_EQ(r.stack_prefaulted_bytes + r.heap_prefaulted_bytes, 0u);
  EXPECT_TRUE(r.warnings.empty()) << all_warnings(r);
  EXPECT_EQ(r.summary(), "priority: unchanged; CPUs: unchanged; memory: not locked");
  EXPECT_EQ(describe_current_thread(), before);
}

TEST(RealtimeSetup, AffinityToOneAllowedCpuApplies) {
  in_thread([] {
    const int cpu = first_allowed_cpu();
    ASSERT_GE(cpu, 0);
    RealtimeRequest request;
    request.cpus = {cpu};
    const RealtimeReport r = apply_realtime(request);
    EXPECT_TRUE(r.affinity_applied);
    EXPECT_TRUE(r.warnings.empty()) << all_warnings(r);
    const cpu_set_t now = thread_affinity();
    EXPECT_EQ(CPU_COUNT(&now), 1);
    EXPECT_TRUE(CPU_ISSET(cpu, &now));
    const std::string list = std::to_string(cpu);
    EXPECT_EQ(r.summary(), "priority: unchanged; CPUs " + list + ": applied; memory: not locked");
    EXPECT_TRUE(contains(describe_current_thread(), "CPUs " + list)) << describe_current_thread();
  });
}

TEST(RealtimeSetup, CpuTheMachineDoesNotHaveIsRefusedByName) {
  in_thread([] {
    const cpu_set_t before = thread_affinity();
    const std::vector<std::vector<int>> requests = {{1000}, {first_allowed_cpu(), 1000}};
    for (const std::vector<int>& cpus : requests) {
      RealtimeRequest request;
      request.cpus = cpus;
      const RealtimeReport r = apply_realtime(request);
      EXPECT_FALSE(r.affinity_applied);
      ASSERT_EQ(r.warnings.size(), 1u);
      EXPECT_TRUE(contains(r.warnings[0], "refused: 1000 not in the process's allowed CPUs"))
          << r.warnings[0];
      EXPECT_TRUE(contains(r.summary(), "1000: refused")) << r.summary();
      const cpu_set_t now = thread_affinity();
      EXPECT_TRUE(CPU_EQUAL(&now, &before));  // nothing applied, not even the valid CPU
    }
  });
}

TEST(RealtimeSetup, NegativeCpuIsRefused) {
  in_thread([] {
    RealtimeRequest request;
    request.cpus = {-1};
    const RealtimeReport r = apply_realtime(request);
    EXPECT_FALSE(r.affinity_applied);
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_TRUE(contains(r.warnings[0], "CPUs -1 refused: -1 not in")) << r.warnings[0];
  });
}

TEST(RealtimeSetup, CpuOutsideTheProcessAllowedSetIsRefusedByName) {
  // In a child whose process affinity is narrowed to one CPU, ask for the next: it either
  // exists and is not allowed, or does not exist; both are refusals naming it.
  const int status = in_child([] {
    const int cpu = first_allowed_cpu();
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(cpu, &one);
    if (sched_setaffinity(0, sizeof one, &one) != 0) return 2;
    RealtimeRequest request;
    request.cpus = {cpu + 1};
    const RealtimeReport r = apply_realtime(request);
    const std::string expected = "refused: " + std::to_string(cpu + 1) +
                                 " not in the process's allowed CPUs " + std::to_string(cpu) + " ";
    return child_check(
        !r.affinity_applied && r.warnings.size() == 1 && contains(r.warnings[0], expected),
        "refusal naming the CPU", r);
  });
  EXPECT_EQ(status, 0);
}

TEST(RealtimeSetup, FifoPriorityOneAppliesOrIsRefusedWithEperm) {
  // The SCHED_FIFO thread only asks and looks, then ends: two cores, no busy work.
  RealtimeReport r;
  int policy = -1;
  int param_policy = -1;
  sched_param param{};
  std::string description;
  in_thread([&] {
    RealtimeRequest request;
    request.rt_priority = 1;
    r = apply_realtime(request);
    policy = sched_getscheduler(0);
    pthread_getschedparam(pthread_self(), &param_policy, &param);
    description = describe_current_thread();
  });
  if (r.priority_applied) {
    EXPECT_EQ(policy, SCHED_FIFO);
    EXPECT_EQ(param_policy, SCHED_FIFO);
    EXPECT_EQ(param.sched_priority, 1);
    EXPECT_TRUE(r.warnings.empty()) << all_warnings(r);
    EXPECT_EQ(r.summary(), "SCHED_FIFO 1: applied; CPUs: unchanged; memory: not locked");
    EXPECT_TRUE(contains(description, "SCHED_FIFO 1,")) << description;
  } else {
    EXPECT_EQ(policy, SCHED_OTHER);
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_TRUE(contains(r.warnings[0], "Operation not permitted (EPERM)")) << r.warnings[0];
    EXPECT_EQ(r.summary(), "SCHED_FIFO 1: refused; CPUs: unchanged; memory: not locked");
  }
  EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);  // the test thread is untouched
}

TEST(RealtimeSetup, FifoWithoutCapSysNiceIsRefusedWithEperm) {
  // The refusal path made certain: no CAP_SYS_NICE and RLIMIT_RTPRIO 0, as for a plain user.
  const int status = in_child([] {
    if (!drop_capability(CAP_SYS_NICE) || !set_limit(RLIMIT_RTPRIO, 0)) return 2;
    RealtimeRequest request;
    request.rt_priority = 10;
    const RealtimeReport r = apply_realtime(request);
    return child_check(!r.priority_applied && r.warnings.size() == 1 &&
                           contains(r.warnings[0],
                                    "SCHED_FIFO 10 refused: Operation not "
                                    "permitted (EPERM)") &&
                           contains(r.warnings[0], "RLIMIT_RTPRIO is 0") &&
                           sched_getscheduler(0) == SCHED_OTHER,
                       "EPERM refusal", r);
  });
  EXPECT_EQ(status, 0);
}

TEST(RealtimeSetup, PriorityOutsideOneToNinetyNineIsRefusedBeforeAnySyscall) {
  for (const int priority : {100, -3}) {
    RealtimeRequest request;
    request.rt_priority = priority;
    const RealtimeReport r = apply_realtime(request);  // main test thread: nothing may change
    EXPECT_FALSE(r.priority_applied);
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_EQ(r.warnings[0], "SCHED_FIFO " + std::to_string(priority) +
                                 " refused: the priority must be 1..99 (0 leaves the policy)");
    EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);
  }
}

TEST(RealtimeSetup, LockMemoryLocksOrWarns) {
  // mlockall is process-wide (MCL_FUTURE too): a child, never the test process. Under ASan the
  // interceptor turns mlockall into a no-op returning 0, which apply_realtime must not call a
  // lock.
  const int status = in_child([] {
    RealtimeRequest request;
    request.lock_memory = true;
    request.prefault_stack_bytes = 64 * 1024;
    request.prefault_heap_bytes = 256 * 1024;
    const RealtimeReport r = apply_realtime(request);
    const bool prefaulted =
        r.stack_prefaulted_bytes == 64 * 1024 && r.heap_prefaulted_bytes == 256 * 1024;
    if (kAsan) {
      return child_check(!r.memory_locked && prefaulted && r.warnings.size() == 2 &&
                             contains(r.warnings[0], "AddressSanitizer ignores mlockall") &&
                             contains(r.warnings[1], "mallopt") &&
                             contains(r.summary(),
                                      "memory: lock refused, 64 KiB stack and "
                                      "256 KiB heap prefaulted"),
                         "ASan: refusal", r);
    }
    if (r.memory_locked) {
      return child_check(prefaulted && r.warnings.empty() && locked_kib() > 0 &&
                             contains(r.summary(), "memory: locked"),
                         "locked", r);
    }
    return child_check(prefaulted && r.warnings.size() == 1 &&
                           contains(r.warnings[0], "memory lock refused: mlockall: "),
                       "refused with a warning", r);
  });
  EXPECT_EQ(status, 0);
}

TEST(RealtimeSetup, LockMemoryBeyondRlimitMemlockIsRefusedWithTheLimit) {
  // As a service without CAP_IPC_LOCK: the whole address space does not fit in 64 KiB.
  const int status = in_child([] {
    if (!drop_capability(CAP_IPC_LOCK) || !set_limit(RLIMIT_MEMLOCK, 64 * 1024)) return 2;
    RealtimeRequest request;
    request.lock_memory = true;
    request.prefault_stack_bytes = 16 * 1024;
    request.prefault_heap_bytes = 16 * 1024;
    const RealtimeReport r = apply_realtime(request);
    const std::string expected =
        kAsan ? "AddressSanitizer ignores mlockall"
              : "mlockall: Cannot allocate memory (ENOMEM); RLIMIT_MEMLOCK is 64 KiB";
    return child_check(!r.memory_locked && !r.warnings.empty() &&
                           contains(r.warnings[0], expected) && r.stack_prefaulted_bytes > 0,
                       "refusal naming RLIMIT_MEMLOCK", r);
  });
  EXPECT_EQ(status, 0);
}

TEST(RealtimeSetup, StackPrefaultIsCutToTheThreadsStack) {
  // A 1 MiB thread asked to prefault 4 MiB of stack would crash; it is cut, with a warning.
  const int status = in_child([] {
    RealtimeReport r;
    pthread_attr_t attr;
    pthread_attr_init(&attr);
    pthread_attr_setstacksize(&attr, 1024 * 1024);
    pthread_t thread;
    const auto body = [](void* out) -> void* {
      RealtimeRequest request;
      request.lock_memory = true;
      request.prefault_stack_bytes = 4 * 1024 * 1024;
      request.prefault_heap_bytes = 0;
      *static_cast<RealtimeReport*>(out) = apply_realtime(request);
      return nullptr;
    };
    if (pthread_create(&thread, &attr, body, &r) != 0) return 2;
    pthread_join(thread, nullptr);
    pthread_attr_destroy(&attr);
    bool cut_warning = false;
    for (const std::string& w : r.warnings)
      cut_warning |= contains(w, "stack prefault cut from 4 MiB");
    return child_check(
        cut_warning && r.stack_prefaulted_bytes > 0 && r.stack_prefaulted_bytes < 1024 * 1024,
        "cut stack prefault", r);
  });
  EXPECT_EQ(status, 0);
}

TEST(RealtimeSetup, DescribeCurrentThreadNamesPolicyAndCpus) {
  const std::string d = describe_current_thread();
  EXPECT_TRUE(contains(d, "tid ")) << d;
  EXPECT_TRUE(contains(d, ": SCHED_OTHER (nice ")) << d;
  EXPECT_TRUE(contains(d, ", CPUs ")) << d;
}

TEST(RealtimeSetup, CpuListsUseTheKernelFormat) {
  EXPECT_EQ(format_cpu_list({0, 1, 2, 4, 6, 7}), "0-2,4,6-7");
  EXPECT_EQ(format_cpu_list({3, 1, 1}), "1,3");
  EXPECT_EQ(format_cpu_list({}), "none");
}

TEST(RealtimeSetup, SummaryIsOneLine) {
  RealtimeReport r;
  r.rt_priority = 80;
  r.cpus = {1};
  r.lock_requested = true;
  r.priority_applied = r.affinity_applied = r.memory_locked = true;
  r.stack_prefaulted_bytes = 512 * 1024;
  r.heap_prefaulted_bytes = 8 * 1024 * 1024;
  EXPECT_EQ(r.summary(),
            "SCHED_FIFO 80: applied; CPUs 1: applied; memory: locked, 512 KiB stack and 8 MiB "
            "heap prefaulted");
  r.lock_on_fault = true;
  EXPECT_TRUE(contains(r.summary(), "memory: locked on fault, 512 KiB")) << r.summary();
}

}  // namespace
}  // namespace zenith::ctl
