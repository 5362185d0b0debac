// zenith-handover-bench [--rounds N]
// What a hand-over between two processes costs on this machine, the figure that decides how
// virtual time is scheduled (docs/decisions.md): a system call, a ping-pong through a futex
// (the waiter sleeps), and a ping-pong by spinning on a shared word, on one CPU and on two.
// Also a page fault on fresh memory: what a heap that is trimmed and touched again costs.
#include <linux/futex.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <new>

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void pin(int cpu) {
  if (cpu < 0) return;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  ::sched_setaffinity(0, sizeof(set), &set);
}

long futex(std::atomic<int>* word, int op, int value) {
  return ::syscall(SYS_futex, reinterpret_cast<int*>(word), op, value, nullptr, nullptr, 0);
}

// How the one whose turn it is not waits: asleep in FUTEX_WAIT, spinning, or giving its CPU
// away with sched_yield until its turn comes (what two processes pinned to one CPU can do).
enum class Wait { kFutex, kSpin, kYield };

// Two processes take turns `rounds` times each: the parent on odd values, the child on even.
// Returns microseconds per hand-over, or a negative value when fork fails.
double ping_pong(Wait wait, int cpu_parent, int cpu_child, int rounds, bool batch = false) {
  const bool sleep_in_futex = wait == Wait::kFutex;
  void* page = ::mmap(nullptr, 4096, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (page == MAP_FAILED) return -1;
  auto* turn = new (page) std::atomic<int>(0);
  const pid_t child = ::fork();
  if (child < 0) return -1;
  const int me = child == 0 ? 0 : 1;
  pin(child == 0 ? cpu_child : cpu_parent);
  if (batch) {
    const sched_param none{};
    ::sched_setscheduler(0, SCHED_BATCH, &none);
  }
  const double start = now_s();
  for (int i = 0; i < rounds; ++i) {
    for (;;) {
      const int v = turn->load(std::memory_order_acquire);
      if ((v & 1) == me) break;
      if (sleep_in_futex) futex(turn, FUTEX_WAIT, v);
      if (wait == Wait::kYield) ::sched_yield();
    }
    turn->fetch_add(1, std::memory_order_release);
    if (sleep_in_futex) futex(turn, FUTEX_WAKE, 1);
  }
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  const double us = (now_s() - start) / (2.0 * rounds) * 1e6;
  ::munmap(page, 4096);
  return us;
}

// Touches 64 MiB of fresh anonymous memory, one write per 4 KiB page: µs per fault.
double page_fault_us() {
  constexpr std::size_t kBytes = std::size_t{64} << 20, kPage = 4096;
  void* p = ::mmap(nullptr, kBytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) return -1.0;
  ::madvise(p, kBytes, MADV_NOHUGEPAGE);  // one fault per small page, as a trimmed heap takes
  auto* bytes = static_cast<volatile char*>(p);
  const double start = now_s();
  for (std::size_t i = 0; i < kBytes; i += kPage) bytes[i] = 1;
  const double us = (now_s() - start) / static_cast<double>(kBytes / kPage) * 1e6;
  ::munmap(p, kBytes);
  return us;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"zenith-handover-bench: what a hand-over between two processes costs here"};
  int rounds = 20000;
  app.add_option("--rounds", rounds, "hand-overs each way")->check(CLI::Range(100, 10'000'000));
  CLI11_PARSE(app, argc, argv);

  const int calls = 200000;
  double start = now_s();
  for (int i = 0; i < calls; ++i) ::syscall(SYS_getppid);
  std::printf("a system call (getppid): %.2f us\n", (now_s() - start) / calls * 1e6);
  std::printf("a page fault on fresh memory: %.2f us\n", page_fault_us());
  const int cpus = static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN));
  std::printf("futex ping-pong, one CPU: %.2f us per hand-over\n",
              ping_pong(Wait::kFutex, 0, 0, rounds));
  std::printf("futex ping-pong, one CPU, SCHED_BATCH: %.2f us per hand-over\n",
              ping_pong(Wait::kFutex, 0, 0, rounds, true));
  std::printf("sched_yield ping-pong, one CPU: %.2f us per hand-over\n",
              ping_pong(Wait::kYield, 0, 0, rounds));
  std::printf("sched_yield ping-pong, one CPU, SCHED_BATCH: %.2f us per hand-over\n",
              ping_pong(Wait::kYield, 0, 0, rounds, true));
  if (cpus >= 2) {
    std::printf("futex ping-pong, two CPUs: %.2f us per hand-over\n",
                ping_pong(Wait::kFutex, 0, 1, rounds));
    std::printf("spinning ping-pong, two CPUs: %.2f us per hand-over\n",
                ping_pong(Wait::kSpin, 0, 1, rounds));
  }
  return 0;
}
