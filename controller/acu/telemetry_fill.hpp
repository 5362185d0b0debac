// The loop's view of a cycle into the fixed-size DDS samples (no allocation).
#pragma once

#include "controller/acu/acu_core.hpp"
#include "controller/acu/acu_dds.hpp"
#include "controller/realtime/cycle_timing.hpp"

namespace zenith::ctl {

struct LoopCounters {
  std::uint64_t cycle = 0;  ///< cycles since start, skipped deadlines included
  std::uint64_t overruns = 0;
  std::uint64_t skipped_cycles = 0;
  std::uint64_t rx_frames = 0;
  std::uint64_t tx_frames = 0;
  std::uint64_t tx_failed = 0;
  std::uint64_t tx_superseded = 0;  ///< BusTransmitter: replaced by a newer frame unsent
  std::uint64_t tx_aborted = 0;     ///< BusTransmitter: withdrawn for a frame of higher priority
  std::uint64_t tx_echo_lost = 0;   ///< BusTransmitter: sent, never confirmed by their echo
  std::uint32_t tx_waiting = 0;     ///< frames waiting in the ACU's queue at the cycle's end
  /// SYNCs on the bus more than kSyncLateNs after their deadline, or not within their cycle.
  std::uint64_t sync_late = 0;
  std::uint64_t telemetry_dropped = 0;
  std::uint64_t page_faults = 0;  ///< the loop thread's, since it started (getrusage)
  /// This cycle's SYNC on the bus (its own-frame echo's timestamp); 0 until it is seen.
  std::int64_t sync_bus_ns = 0;
};

std::uint8_t phase_code(AcuPhase phase) noexcept;

/// AcuTelemetry.control_flags: bit 0 rate limited, 1 acceleration limited, 2 workspace limited,
/// 3 joint limited, 4 integrator clamped, 5 estimate invalid, 6 the calibrated pose did not
/// close (the estimate is the patent's closed form).
std::uint32_t control_flag_bits(const ControlFlags& flags) noexcept;

void fill_telemetry(const AcuCore& core, const CycleFigures& timing, const LoopCounters& counters,
                    AcuTelemetrySample& out) noexcept;

void fill_status(const AcuCore& core, const LoopCounters& counters, AcuStatusSample& out) noexcept;

}  // namespace zenith::ctl
