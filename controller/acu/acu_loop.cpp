#include "controller/acu/acu_loop.hpp"

#include <sys/mman.h>
#include <sys/resource.h>
#include <time.h>

#include <algorithm>

#include "can_frames/frames/canopen_ids.hpp"
#include "controller/mutation/mutant.hpp"

namespace zenith::ctl {
namespace {

// Mutant stall-12ms: once every 100 cycles the loop stops 12 ms on the bus clock before its
// outputs. In real time that is a 12 ms sleep; in virtual time the same sleep lets the clock run
// on (the bus advances it while the ACU waits), so the cycle overruns there too.
constexpr std::int64_t kStallNs = 12'000'000;
constexpr std::uint64_t kStallEveryCycles = 100;
// Mutant compute-3ms: 3 ms of the loop thread's CPU in every cycle, a release ten thousand times
// slower than this one; in virtual time it shows in the compute time alone.
constexpr std::int64_t kExtraComputeNs = 3'000'000;
constexpr std::size_t kPageBytes = 4096;

// The loop thread's page faults so far (minor and major): each is a trip through the kernel's
// fault handler, and a major one waits for a disk.
std::uint64_t thread_page_faults() noexcept {
  rusage u{};
  if (getrusage(RUSAGE_THREAD, &u) != 0) return 0;
  return static_cast<std::uint64_t>(u.ru_minflt) + static_cast<std::uint64_t>(u.ru_majflt);
}

std::int64_t clock_ns(clockid_t id) noexcept {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace

const char* to_string(LoopEnd end) noexcept {
  switch (end) {
    case LoopEnd::kShutDown:
      return "shut down";
    case LoopEnd::kShutdownTimeout:
      return "shutdown timed out";
    case LoopEnd::kEndTime:
      return "end time reached";
    case LoopEnd::kBusClosed:
      return "bus closed";
    case LoopEnd::kBusError:
      return "bus error";
  }
  return "?";
}

AcuLoop::AcuLoop(AcuCore& core, can::Bus& bus, AcuDds* dds, AcuCommandRing* commands,
                 LoopSnapshot* snapshot, StopPredicate stop_requested, FaultEventRing* fault_events)
    : core_(core),
      bus_(bus),
      dds_(dds),
      commands_(commands),
      snapshot_(snapshot),
      stop_requested_(stop_requested),
      fault_events_(fault_events),
      out_(bus, 0),
      timing_(core.config().loop.cycle_ns) {
  if (snapshot_ != nullptr) snapshot_->receiver_expected.store(core.tracking_enabled());
  if (mutant_active(Mutant::kPagePerCycle)) {
    void* page =
        mmap(nullptr, kPageBytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (page != MAP_FAILED) mutant_page_ = static_cast<unsigned char*>(page);
  }
}

AcuLoop::~AcuLoop() {
  if (mutant_page_ != nullptr) munmap(mutant_page_, kPageBytes);
}

void AcuLoop::on_frame(const can::TimedFrame& f) noexcept {
  if (f.own) {
    out_.on_own_frame(f);  // frees its place: the next frame may go
    // Our SYNC as the bus carried it, if it belongs to this cycle (a SYNC held past the next
    // wake-up is that cycle's no longer).
    if (f.frame.id == can::kIdSync && f.t_ns >= cycle_woke_ns_ &&
        f.t_ns < cycle_woke_ns_ + core_.config().loop.cycle_ns) {
      counters_.sync_bus_ns = f.t_ns;
    }
    return;
  }
  out_.on_other_frame(f);
  ++counters_.rx_frames;
  core_.on_frame(f, out_);
}

can::BusStatus AcuLoop::receive(can::TimedFrame& f, std::int64_t deadline_ns) noexcept {
  for (;;) {
    // While frames wait for an echo, the bus must wake us for it.
    if (echo_wake_ != nullptr && out_.blocked() != echo_wake_on_) {
      echo_wake_on_ = out_.blocked();
      echo_wake_(echo_wake_context_, echo_wake_on_);
    }
    const std::int64_t until = std::min(deadline_ns, out_.next_timeout_ns());
    const can::BusStatus st = bus_.receive(f, until);
    if (st == can::BusStatus::kTimeout && until < deadline_ns) {
      out_.poll();  // an echo overdue: the frame is taken as lost, the next one goes
      continue;
    }
    return st;
  }
}

bool AcuLoop::wait_until(std::int64_t deadline_ns) noexcept {
  can::TimedFrame f;
  for (;;) {
    const can::BusStatus st = receive(f, deadline_ns);
    if (st == can::BusStatus::kOk) {
      on_frame(f);
      continue;
    }
    if (st == can::BusStatus::kTimeout) return true;
    last_status_ = st;
    return false;
  }
}

void AcuLoop::wait_for_inputs(std::int64_t window_end_ns) noexcept {
  can::TimedFrame f;
  while (!core_.inputs_complete() || (sync_echo_ && counters_.sync_bus_ns == 0)) {
    const can::BusStatus st = receive(f, window_end_ns);
    if (st != can::BusStatus::kOk) {
      if (st != can::BusStatus::kTimeout) last_status_ = st;
      return;
    }
    on_frame(f);
  }
}

void AcuLoop::take_commands() noexcept {
  if (commands_ == nullptr) return;
  while (pending_count_ < kPendingMax && commands_->pop(pending_[pending_count_])) {
    ++pending_count_;
  }
}

void AcuLoop::apply_due_commands() noexcept {
  const std::int64_t t = core_.sync_ns();
  // Due commands in order of their time, then of arrival (stable: insertion order kept).
  for (;;) {
    std::size_t best = kPendingMax;
    for (std::size_t i = 0; i < pending_count_; ++i) {
      if (pending_[i].at_ns <= t &&
          (best == kPendingMax || pending_[i].at_ns < pending_[best].at_ns)) {
        best = i;
      }
    }
    if (best == kPendingMax) return;
    LoopCommand& c = pending_[best];
    const CommandResult r = core_.execute(c, t);
    if (dds_ != nullptr) {
      dds_->publish_ack(
          c.arrival, c.seq, c.kind,
          r.outcome == CommandOutcome::kApplied ? zenith_acu_kAckApplied : zenith_acu_kAckRefused,
          t, r.reason);
    }
    // Keep arrival order of the rest: shift down (at most 64 small moves).
    for (std::size_t i = best; i + 1 < pending_count_; ++i)
      pending_[i] = std::move(pending_[i + 1]);
    --pending_count_;
  }
}

void AcuLoop::supervise_sync(std::int64_t deadline_ns, bool sync_sent) noexcept {
  // Only with the echo is the SYNC's time on the bus known; a cycle without a SYNC (start-up
  // failed, shut down) has none to be late.
  if (!sync_echo_ || !sync_sent) return;
  const std::int64_t bus_ns = counters_.sync_bus_ns;
  if (bus_ns != 0 && bus_ns - deadline_ns <= kSyncLateNs) return;
  ++counters_.sync_late;
  if (fault_events_ != nullptr) {
    fault_watch_.sync_late(core_.sync_ns(), counters_.cycle,
                           bus_ns == 0 ? -1 : bus_ns - deadline_ns, counters_.sync_late,
                           *fault_events_);
  }
}

void AcuLoop::publish(const CycleFigures& figures) noexcept {
  if (snapshot_ != nullptr) {
    snapshot_->store(core_.phase(), core_.sync_ns(), core_.outputs().commanded.boresight,
                     core_.faults());
  }
  if (fault_events_ != nullptr) fault_watch_.after_cycle(core_, counters_.cycle, *fault_events_);
  if (dds_ == nullptr) return;
  const TransmitterCounters& tx = out_.counters();
  counters_.tx_frames = tx.sent;
  counters_.tx_failed = tx.failed;
  counters_.tx_superseded = tx.superseded;
  counters_.tx_aborted = tx.aborted;
  counters_.tx_echo_lost = tx.echo_lost;
  counters_.tx_waiting = static_cast<std::uint32_t>(out_.waiting());
  fill_telemetry(core_, figures, counters_, telemetry_);
  if (!dds_->publish_telemetry(telemetry_)) ++counters_.telemetry_dropped;
  const std::uint8_t state = telemetry_.state;
  // A late SYNC shows in the status at once the first time, then at most once a second.
  const bool sync_late_news = counters_.sync_late != last_sync_late_ &&
                              (last_sync_late_ == 0 || core_.sync_ns() - status_sync_late_ns_ >=
                                                           FaultWatch::kSyncLateLogEveryNs);
  if (state != last_state_ || telemetry_.faults != last_faults_ || telemetry_.mode != last_mode_ ||
      sync_late_news) {
    fill_status(core_, counters_, status_);
    if (dds_->publish_status(status_)) {
      last_state_ = state;
      last_faults_ = telemetry_.faults;
      last_mode_ = telemetry_.mode;
      if (counters_.sync_late != last_sync_late_) status_sync_late_ns_ = core_.sync_ns();
      last_sync_late_ = counters_.sync_late;
    }
  }
}

LoopEnd AcuLoop::finish(LoopEnd end) noexcept {
  out_.flush();  // the shutdown's last frames (NMT) must not stay behind in our queue
  return end;
}

LoopEnd AcuLoop::run(std::int64_t duration_ns) {
  can::Clock& clock = bus_.clock();
  const std::int64_t cycle_ns = core_.config().loop.cycle_ns;
  const std::int64_t window_ns = core_.config().loop.input_window_ns;
  const std::int64_t start_ns = clock.now_ns();
  const std::int64_t end_ns = duration_ns == kNever ? kNever : start_ns + duration_ns;
  std::int64_t shutdown_deadline_ns = kNever;
  bool end_time_reached = false;

  core_.start(start_ns, out_);
  std::int64_t deadline = start_ns + cycle_ns;
  for (;;) {
    if (!wait_until(deadline)) {
      return finish(last_status_ == can::BusStatus::kClosed ? LoopEnd::kBusClosed
                                                            : LoopEnd::kBusError);
    }
    const std::int64_t woke = clock.now_ns();
    out_.poll();  // what the bus refused as full, echoes overdue
    // Deadlines already gone by are skipped, not run back to back.
    if (woke >= deadline + cycle_ns) {
      const std::int64_t skipped = (woke - deadline) / cycle_ns;
      counters_.skipped_cycles += static_cast<std::uint64_t>(skipped);
      counters_.cycle += static_cast<std::uint64_t>(skipped);
      timing_.note_skipped_cycles(static_cast<std::uint64_t>(skipped));
      deadline += skipped * cycle_ns;
    }

    if (!core_.shutdown_requested()) {
      const bool stop = stop_requested_ != nullptr && stop_requested_();
      if (woke >= end_ns) end_time_reached = true;
      if (stop || end_time_reached) {
        core_.request_shutdown(woke, out_);
        shutdown_deadline_ns = woke + core_.config().loop.shutdown_timeout_ns;
      }
    }

    cycle_woke_ns_ = woke;
    counters_.sync_bus_ns = 0;  // until its echo comes back
    const std::uint64_t syncs_before = core_.master().sync().sent();
    core_.begin_cycle(woke, out_);
    const bool sync_sent = core_.master().sync().sent() != syncs_before;
    wait_for_inputs(deadline + window_ns);
    const clockid_t compute_clock =
        compute_clock_ == ComputeClock::kThreadCpu ? CLOCK_THREAD_CPUTIME_ID : CLOCK_MONOTONIC;
    const std::int64_t compute_start_mono = clock_ns(compute_clock);
    take_commands();
    apply_due_commands();
    if (mutant_active(Mutant::kStall12ms) &&
        counters_.cycle % kStallEveryCycles == kStallEveryCycles - 1) {
      (void)clock.sleep_until(clock.now_ns() + kStallNs);
    }
    if (mutant_active(Mutant::kCompute3ms)) {
      const std::int64_t until = clock_ns(CLOCK_THREAD_CPUTIME_ID) + kExtraComputeNs;
      while (clock_ns(CLOCK_THREAD_CPUTIME_ID) < until) {
      }
    }
    if (mutant_page_ != nullptr) {
      // Mutant page-per-cycle: the page handed back and written again, a fresh zero page each
      // time (with the memory locked, as configured, the kernel refuses to drop it).
      (void)madvise(mutant_page_, kPageBytes, MADV_DONTNEED);
      mutant_page_[counters_.cycle % kPageBytes] = 1;
    }
    core_.end_cycle(clock.now_ns(), out_);
    const std::int64_t compute_end_mono = clock_ns(compute_clock);
    counters_.page_faults = thread_page_faults();

    // Compute is measured on CLOCK_MONOTONIC or the thread's CPU clock (set_compute_clock; in
    // virtual time the bus clock stands still while we compute) and placed on the bus timeline
    // for the overrun test.
    CycleSample s;
    s.deadline_ns = deadline;
    s.woke_ns = woke;
    s.compute_start_ns = clock.now_ns() - (compute_end_mono - compute_start_mono);
    s.compute_end_ns = clock.now_ns();
    const CycleFigures figures = timing_.add(s);
    if (figures.overrun) ++counters_.overruns;
    supervise_sync(deadline, sync_sent);
    publish(figures);
    ++counters_.cycle;
    if (hook_ != nullptr) hook_(hook_context_, core_);

    if (core_.shut_down()) return finish(end_time_reached ? LoopEnd::kEndTime : LoopEnd::kShutDown);
    if (woke >= shutdown_deadline_ns) return finish(LoopEnd::kShutdownTimeout);
    // Mutant relative-deadline: each cycle scheduled from its wake-up, so every wake-up's
    // latency adds to the period.
    if (mutant_active(Mutant::kRelativeDeadline)) deadline = woke;
    deadline += cycle_ns;
  }
}

}  // namespace zenith::ctl
