// Orderly shutdown of the drives: stop motion, disable each drive through the controlword, and
// only then (optionally) take the nodes out of operational. No drive is left enabled: one that
// does not confirm switch on disabled in time is sent NMT stop whatever the option, so that its
// abort connection option (0x6007) and loss of RPDOs act on it.
//
//   hold         targets frozen at the last one; wait until every enabled drive reports
//                |velocity actual| <= standstill_velocity_pu_s twice in a row
//                (standstill_timeout_ns, else quick stop: the drive's own ramp). A drive whose
//                status is missing cannot show standstill: quick stop at once.
//   quick stop   only after the hold failed: wait until no drive (that still reports) is in
//                operation enabled
//   disable      graceful disable (0x07, 0x06, 0x00), every drive in switch on disabled or fault
//                within disable_timeout_ns
//   NMT          pre-operational or stopped for every node, or nothing
#pragma once

#include <array>
#include <cstdint>

#include "controller/canopen/drive_commander.hpp"
#include "controller/canopen/events.hpp"
#include "controller/canopen/frame_output.hpp"
#include "controller/canopen/master_config.hpp"
#include "controller/canopen/node_slots.hpp"
#include "controller/canopen/pdo_input.hpp"

namespace zenith::ctl::canopen {

enum class NmtAfterShutdown : std::uint8_t { kNone, kPreOperational, kStopped };
enum class ShutdownPhase : std::uint8_t { kIdle, kHolding, kQuickStopping, kDisabling, kDone };

std::string_view to_string(ShutdownPhase phase) noexcept;

using DriveCommanders = std::array<DriveCommander, kDriveCount>;

class ShutdownSequence {
 public:
  /// silent_after_cycles: a drive whose status has been missing this long cannot confirm
  /// anything (CycleConfig::pdo_missing_limit_cycles).
  ShutdownSequence(const ShutdownConfig& config, std::uint32_t silent_after_cycles,
                   const NodeSlots& slots, EventLog& events) noexcept;

  void begin(std::int64_t now_ns, NmtAfterShutdown after, DriveCommanders& drives) noexcept;
  /// Before the commanders' update of the cycle.
  void advance(std::int64_t now_ns, DriveCommanders& drives, const PdoInput& inputs,
               FrameOutput& out) noexcept;
  ShutdownPhase phase() const noexcept { return phase_; }
  bool done() const noexcept { return phase_ == ShutdownPhase::kDone; }
  /// Drives that did not confirm switch on disabled (sent NMT stop instead).
  int forced_drives() const noexcept { return forced_; }

 private:
  void disable_all(std::int64_t now_ns, DriveCommanders& drives) noexcept;
  void finish(std::int64_t now_ns, DriveCommanders& drives, FrameOutput& out) noexcept;

  bool silent(const PdoInput& inputs, int leg) const noexcept;

  ShutdownConfig config_;
  std::uint32_t silent_after_cycles_;
  const NodeSlots& slots_;
  EventLog& events_;
  ShutdownPhase phase_ = ShutdownPhase::kIdle;
  NmtAfterShutdown after_ = NmtAfterShutdown::kNone;
  std::int64_t since_ns_ = 0;
  std::array<int, kDriveCount> still_cycles_{};
  std::array<std::uint64_t, kDriveCount> velocity_count_{};
  int forced_ = 0;
};

}  // namespace zenith::ctl::canopen
