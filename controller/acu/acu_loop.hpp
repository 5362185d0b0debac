// The ACU's 10 ms loop over a bus: absolute deadlines on the bus clock (CLOCK_MONOTONIC in real
// time, the built-in bus's clock in virtual time), frames fed to the core as they arrive, the
// cycle's commands applied at their times, telemetry and status out without blocking.
//
//   deadline t_k ── SYNC ── drive TPDOs (≤ input window) ── compute ── RPDOs ── … ── t_k+1
//
// A cycle that ends after the next deadline is an overrun; deadlines already past are skipped
// (counted), never caught up in a burst. The core's frames go out through a BusTransmitter, in
// CAN priority order. A SYNC on the bus more than kSyncLateNs after its deadline, or not at all
// within its cycle, is a late SYNC (counted, logged). Nothing in run() allocates after the first
// cycle.
#pragma once

#include <array>
#include <cstdint>

#include "can_frames/bus/bus.hpp"
#include "controller/acu/acu_core.hpp"
#include "controller/acu/acu_dds.hpp"
#include "controller/acu/bus_transmitter.hpp"
#include "controller/acu/fault_events.hpp"
#include "controller/acu/telemetry_fill.hpp"
#include "controller/realtime/cycle_timing.hpp"

namespace zenith::ctl {

enum class LoopEnd : std::uint8_t {
  kShutDown,         ///< stop requested, drives disabled, nodes pre-operational
  kShutdownTimeout,  ///< stop requested, the drives did not confirm in time
  kEndTime,          ///< the requested duration passed (then shut down as for a stop)
  kBusClosed,        ///< the bus went away: nothing can be commanded any more
  kBusError,
};
const char* to_string(LoopEnd end) noexcept;

/// Tells the loop to stop (SIGTERM); polled once per cycle.
using StopPredicate = bool (*)() noexcept;

/// TIM-1 (docs/requirements.md): the SYNC period within ±1 ms of 10 ms. A SYNC whose end of
/// transmission is later than this after its deadline is late.
inline constexpr std::int64_t kSyncLateNs = 1'000'000;

class AcuLoop {
 public:
  /// `dds`, `commands` and `fault_events` may be null (no DDS, no fault log). The loop thread
  /// is the caller of run().
  AcuLoop(AcuCore& core, can::Bus& bus, AcuDds* dds, AcuCommandRing* commands,
          LoopSnapshot* snapshot, StopPredicate stop_requested,
          FaultEventRing* fault_events = nullptr);

  /// Runs until a stop request (then shuts the network down), the bus closing, or
  /// `duration_ns` after the start on the bus clock (kNever: no end).
  LoopEnd run(std::int64_t duration_ns);
  ~AcuLoop();
  AcuLoop(const AcuLoop&) = delete;
  AcuLoop& operator=(const AcuLoop&) = delete;

  static constexpr std::int64_t kNever = INT64_MAX;

  const CycleTiming& timing() const noexcept { return timing_; }
  const LoopCounters& counters() const noexcept { return counters_; }
  /// What the cycle's compute time is measured on: CLOCK_MONOTONIC (real time: what the
  /// outputs waited for, preemption included), or the loop thread's CPU clock (virtual time,
  /// where the bus clock stands still while the ACU computes and the wall clock counts the
  /// other processes' turns: the thread's own CPU time shows a slower release all the same).
  enum class ComputeClock { kMonotonic, kThreadCpu };
  void set_compute_clock(ComputeClock clock) noexcept { compute_clock_ = clock; }

  /// The bus echoes our frames (BusOptions::receive_own_frames): the transmitter sends in
  /// priority order, releasing frames on their echoes (`tx_window`: unconfirmed frames at most
  /// where the bus cannot withdraw them; 0: all at once, a FIFO); the input window also waits
  /// for the SYNC's echo, so that the cycle's telemetry carries the SYNC's bus time even when
  /// the drives answered before the echo was read; late SYNCs are counted. `tx_abort` false:
  /// never withdraw a frame, as on SocketCAN. Before run() only.
  void set_own_frame_echo(bool on, std::size_t tx_window = 1, bool tx_abort = true) noexcept {
    sync_echo_ = on;
    out_.set_window(on ? tx_window : 0);
    if (!tx_abort) out_.disable_abort();
  }

  /// Called with true when frames wait for an echo to go out, false when none do: a bus whose
  /// receive wakes only for some frames (the built-in bus's wake filters in virtual time) must
  /// then wake for our own echoes too. May be null.
  void set_echo_wake(void (*wake)(void*, bool), void* context) noexcept {
    echo_wake_ = wake;
    echo_wake_context_ = context;
  }
  const BusTransmitter& transmitter() const noexcept { return out_; }

  /// Called once after each cycle's work (tests: the allocation check). May be null.
  void set_cycle_hook(void (*hook)(void*, const AcuCore&), void* context) noexcept {
    hook_ = hook;
    hook_context_ = context;
  }

 private:
  /// The bus's receive, woken also for the transmitter's timeouts.
  can::BusStatus receive(can::TimedFrame& out, std::int64_t deadline_ns) noexcept;
  bool wait_until(std::int64_t deadline_ns) noexcept;  ///< false: the bus ended
  /// Others' frames to the core; our own echoes (receive_own_frames) give the SYNC's bus time.
  void on_frame(const can::TimedFrame& frame) noexcept;
  void wait_for_inputs(std::int64_t window_end_ns) noexcept;
  void take_commands() noexcept;
  void apply_due_commands() noexcept;
  void supervise_sync(std::int64_t deadline_ns, bool sync_sent) noexcept;
  void publish(const CycleFigures& figures) noexcept;
  LoopEnd finish(LoopEnd end) noexcept;

  AcuCore& core_;
  can::Bus& bus_;
  AcuDds* dds_;
  AcuCommandRing* commands_;
  LoopSnapshot* snapshot_;
  StopPredicate stop_requested_;
  FaultEventRing* fault_events_;
  BusTransmitter out_;
  FaultWatch fault_watch_;
  CycleTiming timing_;
  LoopCounters counters_;
  can::BusStatus last_status_ = can::BusStatus::kOk;

  static constexpr std::size_t kPendingMax = 64;
  std::array<LoopCommand, kPendingMax> pending_{};
  std::size_t pending_count_ = 0;

  AcuTelemetrySample telemetry_{};
  AcuStatusSample status_{};
  std::uint8_t last_state_ = 0xFF;
  std::uint32_t last_faults_ = 0xFFFFFFFF;
  std::uint8_t last_mode_ = 0xFF;
  std::uint64_t last_sync_late_ = 0;
  std::int64_t status_sync_late_ns_ = 0;  ///< status last republished for a late SYNC
  void (*hook_)(void*, const AcuCore&) = nullptr;
  void* hook_context_ = nullptr;
  ComputeClock compute_clock_ = ComputeClock::kMonotonic;
  std::int64_t cycle_woke_ns_ = 0;
  bool sync_echo_ = false;
  void (*echo_wake_)(void*, bool) = nullptr;
  void* echo_wake_context_ = nullptr;
  bool echo_wake_on_ = false;
  unsigned char* mutant_page_ = nullptr;  ///< mutant page-per-cycle only
};

}  // namespace zenith::ctl
