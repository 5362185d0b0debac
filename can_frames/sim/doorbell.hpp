// A doorbell between processes on a shared page: the waiter spins briefly on a sequence word,
// then sleeps in FUTEX_WAIT; the ringer issues FUTEX_WAKE only when the waiter said it sleeps.
// On this project's VMs a futex hand-off to a sleeping process costs ~10 µs, to a spinning one
// well under 1 µs, so short waits (a virtual-time round trip) stay in the spin phase.
//
// It is an event count, so no wake-up is lost: take a key, check your condition, then wait
// with the key; a ring after the key was taken makes the wait return at once.
//
// Spinning only pays while the spinner has a CPU of its own. A spinner that is runnable but
// not running is worse than a sleeper: it triggers no wake-up preemption, so the thread with
// work waits for the spinner's time slice. Hence `waking`: a count, shared by every bell of a
// bus, of threads woken from FUTEX_WAIT that have not run yet; spinners yield while it is
// non-zero. This VM's kernel also packs threads onto few CPUs (sched_vcpu_pack), so waiter and
// ringer often share one: each publishes the CPU it spins on, a waiter on its ringer's CPU
// sleeps at once, and a ringer that spins where a waiter spins yields every round. A spinner
// that finds itself descheduled (a gap in its clock) stops spinning.
//
// A waiter confined to one CPU with its ringer (virtual time on one CPU) can instead give the
// CPU away with sched_yield before it sleeps (SpinPolicy::yield_first): the ringer then finds it
// awake and makes no system call, and the hand-over is one yield instead of a futex wake and a
// futex sleep (zenith-handover-bench: 4.6 µs against 6.8 µs here). It stops yielding and sleeps
// as soon as its yields come back at once (nobody else wants the CPU, so the ringer is not
// there to run).
#pragma once

#include <atomic>
#include <cstdint>

namespace zenith::can::sim {

/// One waiter at a time, any number of ringers. Lives in shared memory: plain atomics only.
struct alignas(64) Doorbell {
  std::atomic<std::uint32_t> seq{0};       ///< bumped by every ring (the futex word)
  std::atomic<std::uint32_t> sleeping{0};  ///< the waiter is (about to be) in FUTEX_WAIT
  std::atomic<std::uint32_t> hint{0};      ///< free for the owner's protocol (a flag)
};
static_assert(std::atomic<std::uint32_t>::is_always_lock_free);

/// How a wait spends its time before the deadline.
struct SpinPolicy {
  std::int64_t spin_ns = 0;  ///< spin this long after the wait starts before sleeping
  /// Precise deadlines: sleep only until deadline − lead_ns, then spin to the deadline, since a
  /// futex timeout here fires 18 µs late (median; 34 µs p99). 0: trust the kernel's timer.
  std::int64_t lead_ns = 0;
  /// The bus's count of woken threads waiting for a CPU (see above); may be null.
  std::atomic<std::int32_t>* waking = nullptr;
  /// The CPU of the thread that will ring (-1: none); may be null. A waiter on that CPU does
  /// not spin (the ringer could not run meanwhile), and yields if it finds the ringer there.
  const std::atomic<std::int32_t>* ringer_cpu = nullptr;
  /// Where this waiter spins, published for the ringer (-1 while it does not); may be null.
  std::atomic<std::int32_t>* spinning_cpu = nullptr;
  /// Before any spin or sleep, yield the CPU while others on it run (see above), for at most
  /// 1 ms.
  bool yield_first = false;
};

/// A run of yields before a sleep (SpinPolicy::yield_first): after each yield that found the bell
/// not rung, next() with the clock says whether to yield again. The run ends at the wait's
/// deadline, 1 ms after its start (a waiter that others keep off its CPU that long sleeps, and its
/// ringer pays the futex wake), or after two yields in a row that came back within 1.5 µs: alone
/// a yield takes about 0.8 µs here, one that hands the CPU over and back two context switches, over
/// 3 µs, so nobody else wanted the CPU and the one that will ring is not there to run.
class YieldRun {
 public:
  static constexpr std::int64_t kForNs = 1'000'000;
  static constexpr std::int64_t kAloneNs = 1'500;
  enum class Step : std::uint8_t { kYieldAgain, kDeadline, kSleep };
  YieldRun(std::int64_t start_ns, std::int64_t end_ns) noexcept;
  Step next(std::int64_t now_ns) noexcept;

 private:
  std::int64_t stop_ns_, end_ns_, before_ns_;
  int alone_ = 0;  // yields in a row that came back at once
};

/// Waits of this process that found their bell rung only when their 20 ms guard expired.
std::uint64_t late_wakeups() noexcept;

/// A spin loop's pause (the sibling hyperthread, and the power, get the pipeline meanwhile).
inline void cpu_relax() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

/// The CPU this thread runs on (rseq: a memory read), -1 if unknown.
std::int32_t current_cpu() noexcept;

/// The key to wait with: take it before checking the condition the bell announces.
inline std::uint32_t doorbell_key(const Doorbell& bell) noexcept {
  return bell.seq.load(std::memory_order_acquire);
}

/// Announces new data (publish it first). Async-signal-safe. A system call only when the
/// waiter sleeps, and then by one ringer only (it counts the wake-up in `waking`).
void ring(Doorbell& bell, std::atomic<std::int32_t>* waking) noexcept;

/// Waits until the bell rings after `key` was taken, or until `deadline_ns` on CLOCK_MONOTONIC
/// (INT64_MAX: no deadline). True when it rang (or may have: a signal also returns true, so
/// the caller re-checks its condition), false at the deadline. No single futex sleep lasts
/// over 20 ms: a wake-up lost in the kernel costs at most that, and is counted (late_wakeups).
bool wait(Doorbell& bell, std::uint32_t key, std::int64_t deadline_ns,
          const SpinPolicy& policy) noexcept;

}  // namespace zenith::can::sim
