// The ACU's 10 ms loop over a bus: absolute deadlines on the bus clock (CLOCK_MONOTONIC in real
// time, the built-in bus's clock in virtual time), frames fed to the core as they arrive, the
// cycle's commands applied at their times, telemetry and status out without blocking.
//
//   deadline t_k ── SYNC ── drive TPDOs (≤ input window) ── compute ── RPDOs ── … ── t_k+1
//
// A cycle that ends after the next deadline is an overrun; deadlines already past are skipped
// (counted), never caught up in a burst. Nothing in run() allocates after the first cycle.
#pragma once

#include <array>
#include <cstdint>

#include "can_frames/bus/bus.hpp"
#include "controller/acu/acu_core.hpp"
#include "controller/acu/acu_dds.hpp"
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

/// The core's frames to the bus; a refused frame is counted, never retried here.
class BusFrameOutput final : public canopen::FrameOutput {
 public:
  explicit BusFrameOutput(can::Bus& bus) noexcept : bus_(bus) {}
  bool send(const can::CanFrame& frame) noexcept override {
    if (bus_.send(frame) == can::BusStatus::kOk) {
      ++sent_;
      return true;
    }
    ++failed_;
    return false;
  }
  std::uint64_t sent() const noexcept { return sent_; }
  std::uint64_t failed() const noexcept { return failed_; }

 private:
  can::Bus& bus_;
  std::uint64_t sent_ = 0, failed_ = 0;
};

/// Tells the loop to stop (SIGTERM); polled once per cycle.
using StopPredicate = bool (*)() noexcept;

class AcuLoop {
 public:
  /// `dds` and `commands` may be null (no DDS). The loop thread is the caller of run().
  AcuLoop(AcuCore& core, can::Bus& bus, AcuDds* dds, AcuCommandRing* commands,
          LoopSnapshot* snapshot, StopPredicate stop_requested);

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

  /// The bus echoes our frames (BusOptions::receive_own_frames): the input window also waits
  /// for the SYNC's echo, so that the cycle's telemetry carries the SYNC's bus time even when
  /// the drives answered before the echo was read.
  void set_sync_echo(bool on) noexcept { sync_echo_ = on; }

  /// Called once after each cycle's work (tests: the allocation check). May be null.
  void set_cycle_hook(void (*hook)(void*, const AcuCore&), void* context) noexcept {
    hook_ = hook;
    hook_context_ = context;
  }

 private:
  bool wait_until(std::int64_t deadline_ns) noexcept;  ///< false: the bus ended
  /// Others' frames to the core; our own echoes (receive_own_frames) give the SYNC's bus time.
  void on_frame(const can::TimedFrame& frame) noexcept;
  void wait_for_inputs(std::int64_t window_end_ns) noexcept;
  void take_commands() noexcept;
  void apply_due_commands() noexcept;
  void publish(const CycleFigures& figures) noexcept;

  AcuCore& core_;
  can::Bus& bus_;
  AcuDds* dds_;
  AcuCommandRing* commands_;
  LoopSnapshot* snapshot_;
  StopPredicate stop_requested_;
  BusFrameOutput out_;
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
  void (*hook_)(void*, const AcuCore&) = nullptr;
  void* hook_context_ = nullptr;
  ComputeClock compute_clock_ = ComputeClock::kMonotonic;
  std::int64_t cycle_woke_ns_ = 0;
  bool sync_echo_ = false;
  unsigned char* mutant_page_ = nullptr;  ///< mutant page-per-cycle only
};

}  // namespace zenith::ctl
