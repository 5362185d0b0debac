#include "can_frames/sim/doorbell.hpp"

#include <linux/futex.h>
#include <sched.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <ctime>
#include <limits>

#include "can_frames/bus/real_time_clock.hpp"

namespace zenith::can::sim {
namespace {

constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();
// A gap this long between two looks at the clock means we were descheduled: somebody else
// needs the CPU, so spinning on has stopped paying.
constexpr std::int64_t kDescheduledNs = 30'000;
// No futex sleep lasts longer than this: the bell is looked at again after it. On the
// development VM about one ping-pong in six of 20000 rounds lost a wake-up (a ring whose
// FUTEX_WAKE never woke the sleeper, though the protocol below is sound on paper and the
// lost one is rare); with the guard such a loss costs this much and is counted.
constexpr std::int64_t kSleepGuardNs = 20'000'000;
std::atomic<std::uint64_t> g_late_wakeups{0};

// Shared (not FUTEX_PRIVATE): the word is in a MAP_SHARED mapping of another process.
std::uint32_t* futex_word(std::atomic<std::uint32_t>& a) noexcept {
  return reinterpret_cast<std::uint32_t*>(&a);
}

// Returns 0 when woken (or the value had changed), else the errno (ETIMEDOUT, EINTR).
int futex_wait_until(std::atomic<std::uint32_t>& word, std::uint32_t expected,
                     std::int64_t deadline_ns) noexcept {
  timespec ts{};
  const timespec* tp = nullptr;
  if (deadline_ns != kNever) {
    ts.tv_sec = static_cast<time_t>(deadline_ns / 1'000'000'000);
    ts.tv_nsec = static_cast<long>(deadline_ns % 1'000'000'000);
    tp = &ts;
  }
  // FUTEX_WAIT_BITSET takes an absolute CLOCK_MONOTONIC deadline: no drift over retries.
  const long r = ::syscall(SYS_futex, futex_word(word), FUTEX_WAIT_BITSET, expected, tp, nullptr,
                           FUTEX_BITSET_MATCH_ANY);
  if (r == 0 || errno == EAGAIN) return 0;
  return errno;
}

enum class Spin : std::uint8_t { kRang, kEnded, kDescheduled };

// Spins until the bell rings or the clock reaches end_ns. Reads the clock every 16 pauses
// (about 0.3 µs here) so that the bound holds without a clock read per iteration.
Spin spin_until(const Doorbell& bell, std::uint32_t key, std::int64_t end_ns,
                const SpinPolicy& policy) noexcept {
  std::int64_t last = monotonic_now_ns();
  for (;;) {
    for (int i = 0; i < 16; ++i) {
      if (bell.seq.load(std::memory_order_acquire) != key) return Spin::kRang;
      cpu_relax();
    }
    // Yield every round while a thread that has work may be queued behind us on this CPU:
    // one just woken from its futex, or the ringer itself. A yield hands the CPU over in
    // ~1.5 µs here; a sleep would cost the next wake-up ~15 µs.
    if ((policy.waking && policy.waking->load(std::memory_order_relaxed) > 0) ||
        (policy.ringer_cpu && policy.ringer_cpu->load(std::memory_order_relaxed) == current_cpu()))
      ::sched_yield();
    const std::int64_t now = monotonic_now_ns();
    if (now >= end_ns) return Spin::kEnded;
    if (now - last > kDescheduledNs) return Spin::kDescheduled;
    last = now;
  }
}

// Gives the CPU away until the bell rings, or the run of yields ends (YieldRun).
Spin yield_until(const Doorbell& bell, std::uint32_t key, std::int64_t end_ns) noexcept {
  YieldRun run(monotonic_now_ns(), end_ns);
  for (;;) {
    ::sched_yield();
    if (bell.seq.load(std::memory_order_acquire) != key) return Spin::kRang;
    switch (run.next(monotonic_now_ns())) {
      case YieldRun::Step::kYieldAgain:
        break;
      case YieldRun::Step::kDeadline:
        return Spin::kEnded;
      case YieldRun::Step::kSleep:
        return Spin::kDescheduled;
    }
  }
}

// After a sleep: if a ringer claimed our wake-up, it counted it in `waking`; we have run now.
void settle_after_sleep(Doorbell& bell, std::atomic<std::int32_t>* waking) noexcept {
  if (bell.sleeping.exchange(0, std::memory_order_seq_cst) == 0 && waking)
    waking->fetch_sub(1, std::memory_order_relaxed);
}

}  // namespace

YieldRun::YieldRun(std::int64_t start_ns, std::int64_t end_ns) noexcept
    : stop_ns_(end_ns - start_ns < kForNs ? end_ns : start_ns + kForNs),
      end_ns_(end_ns),
      before_ns_(start_ns) {}

YieldRun::Step YieldRun::next(std::int64_t now_ns) noexcept {
  if (now_ns >= stop_ns_) return now_ns >= end_ns_ ? Step::kDeadline : Step::kSleep;
  alone_ = now_ns - before_ns_ < kAloneNs ? alone_ + 1 : 0;
  before_ns_ = now_ns;
  return alone_ >= 2 ? Step::kSleep : Step::kYieldAgain;
}

std::int32_t current_cpu() noexcept { return ::sched_getcpu(); }

void ring(Doorbell& bell, std::atomic<std::int32_t>* waking) noexcept {
  // seq_cst on both sides: either the waiter's re-check after announcing sleep sees this bump,
  // or this load sees its announcement. Exactly one ringer claims a sleeper (the exchange).
  bell.seq.fetch_add(1, std::memory_order_seq_cst);
  if (bell.sleeping.load(std::memory_order_seq_cst) != 0 &&
      bell.sleeping.exchange(0, std::memory_order_seq_cst) != 0) {
    if (waking) waking->fetch_add(1, std::memory_order_relaxed);
    ::syscall(SYS_futex, futex_word(bell.seq), FUTEX_WAKE, INT_MAX, nullptr, nullptr, 0);
  }
}

namespace {

// Publishes where we spin while it lives.
class SpinningHere {
 public:
  explicit SpinningHere(std::atomic<std::int32_t>* where) noexcept : where_(where) {
    if (where_) where_->store(current_cpu(), std::memory_order_relaxed);
  }
  ~SpinningHere() { stop(); }
  void stop() noexcept {
    if (where_) where_->store(-1, std::memory_order_relaxed);
    where_ = nullptr;
  }

 private:
  std::atomic<std::int32_t>* where_;
};

bool wait_spinning(Doorbell& bell, std::uint32_t key, std::int64_t deadline_ns,
                   const SpinPolicy& policy, SpinningHere& spinning) noexcept {
  const std::int64_t start = monotonic_now_ns();
  // On the ringer's CPU a spin only delays the ring: sleep at once (the ringer yields to a
  // woken thread, see `waking`).
  const bool shared =
      policy.ringer_cpu && policy.ringer_cpu->load(std::memory_order_relaxed) == current_cpu();
  if (policy.yield_first) {
    const Spin y = yield_until(bell, key, deadline_ns);
    if (y != Spin::kDescheduled) return y == Spin::kRang;
  }
  if (policy.spin_ns > 0 && !shared) {
    const std::int64_t spin_end =
        deadline_ns - start < policy.spin_ns ? deadline_ns : start + policy.spin_ns;
    if (spin_until(bell, key, spin_end, policy) == Spin::kRang) return true;
  }
  for (;;) {
    const std::int64_t now = monotonic_now_ns();
    if (now >= deadline_ns) return false;
    const std::int64_t sleep_end =
        deadline_ns != kNever && policy.lead_ns > 0 ? deadline_ns - policy.lead_ns : deadline_ns;
    if (sleep_end <= now) {
      // Within the spin margin before a precise deadline: spin to it, even if descheduled once.
      Spin s;
      do {
        s = spin_until(bell, key, deadline_ns, policy);
      } while (s == Spin::kDescheduled);
      return s == Spin::kRang;
    }
    spinning.stop();
    bell.sleeping.store(1, std::memory_order_seq_cst);
    if (bell.seq.load(std::memory_order_seq_cst) != key) {
      settle_after_sleep(bell, policy.waking);
      return true;
    }
    const bool guarded = sleep_end - now > kSleepGuardNs;
    const int e = futex_wait_until(bell.seq, key, guarded ? now + kSleepGuardNs : sleep_end);
    settle_after_sleep(bell, policy.waking);
    if (bell.seq.load(std::memory_order_acquire) != key) {
      // Rung, yet we slept to the guard: the wake-up was lost on the way.
      if (e == ETIMEDOUT && guarded) g_late_wakeups.fetch_add(1, std::memory_order_relaxed);
      return true;
    }
    if (e == EINTR) return true;  // let the caller look at its stop flag
    // ETIMEDOUT (or a spurious wake-up): the loop spins the margin, or sleeps on.
  }
}

}  // namespace

std::uint64_t late_wakeups() noexcept { return g_late_wakeups.load(std::memory_order_relaxed); }

bool wait(Doorbell& bell, std::uint32_t key, std::int64_t deadline_ns,
          const SpinPolicy& policy) noexcept {
  if (bell.seq.load(std::memory_order_acquire) != key) return true;
  SpinningHere spinning(policy.spinning_cpu);
  return wait_spinning(bell, key, deadline_ns, policy, spinning);
}

}  // namespace zenith::can::sim
