// CiA 402 drive commander for one drive: from the statusword of each cycle to the controlword of
// the RPDO, with the enable, disable, quick stop and fault reset sequences. State-driven: the
// controlword depends on the state the drive reports, so a late or repeated TPDO never makes the
// commander skip a state, and each command is a level the drive may see twice without harm.
//
//   enable:  switch on disabled -0x06-> ready to switch on -0x07-> switched on -0x0F-> operation
//            enabled, waiting for each state (state_timeout_ns each). From fault: bit 7 low for a
//            cycle, then high (the rising edge) until switch on disabled, up to
//            fault_reset_attempts times. From quick stop active: wait for the drive's own ramp to
//            end in switch on disabled (quick_stop_wait_ns), then disable voltage.
//   disable: operation enabled -0x07-> switched on -0x06-> ready to switch on -0x00-> switch on
//            disabled; disable voltage (0x00) at once after disable_timeout_ns (or at once
//            with disable_at_once).
//   quick stop: 0x02 until the drive is in quick stop active or switch on disabled.
//
// Targets: until the drive reports operation enabled the target sent is its position actual;
// the first sample in operation enabled fixes enable_position_pu() and the target stays there
// until set_target_pu, so enabling never makes a joint jump. A drive that leaves operation
// enabled on its own (quick stop by RPDO timeout, fault) is not re-enabled automatically: the
// caller must ask again (enable() includes the fault reset).
#pragma once

#include <cstdint>

#include "controller/canopen/cia402.hpp"
#include "controller/canopen/events.hpp"
#include "controller/canopen/pdo_input.hpp"
#include "controller/canopen/sdo_client.hpp"

namespace zenith::ctl::canopen {

struct DriveCommanderConfig {
  std::int64_t state_timeout_ns = 500 * kNsPerMs;     ///< each enable step, each reset attempt
  std::int64_t quick_stop_wait_ns = 2000 * kNsPerMs;  ///< quick stop active before 0x00
  std::int64_t disable_timeout_ns = 1000 * kNsPerMs;  ///< graceful disable before 0x00
  int fault_reset_attempts = 3;
  /// Largest accepted change of target between two set_target_pu calls; 0: no limit.
  std::uint32_t max_target_step_pu = 0;
};

enum class DriveGoal : std::uint8_t { kDisabled, kEnabled, kQuickStop };

std::string_view to_string(DriveGoal goal) noexcept;

struct DriveOutput {
  bool send = false;  ///< false until the drive's state is known (first TPDO1)
  std::uint16_t controlword = kCwDisableVoltage;
  std::int32_t target_pu = 0;
};

class DriveCommander {
 public:
  DriveCommander(std::uint8_t node, const DriveCommanderConfig& config, EventLog& events) noexcept;

  /// Forgets the drive (a new start-up): goal disabled, state unknown.
  void reset() noexcept;
  void enable(std::int64_t now_ns) noexcept;
  void disable(std::int64_t now_ns) noexcept;
  /// Disable voltage (0x00) from the next RPDO on, without the graceful steps: every state but
  /// fault obeys it at once (CiA 402 transitions 7, 9, 10, 12).
  void disable_at_once(std::int64_t now_ns) noexcept;
  void quick_stop(std::int64_t now_ns) noexcept;
  /// Refuses new targets (shutdown holds the last one).
  void freeze_targets(bool frozen) noexcept { frozen_ = frozen; }

  /// Once per cycle with the latest TPDO1 sample: the RPDO to send.
  DriveOutput update(const DriveStatusSample& status, std::int64_t now_ns) noexcept;
  /// A new target; false (and kTargetRejected for a too large step) unless enabled().
  bool set_target_pu(std::int32_t target_pu, std::int64_t now_ns) noexcept;

  DriveGoal goal() const noexcept { return goal_; }
  DriveState state() const noexcept { return state_; }
  /// Operation enabled and accepting targets.
  bool enabled() const noexcept { return enabled_; }
  /// The last request ended in a timeout or a failed fault reset (cleared by the next request).
  bool failed() const noexcept { return failed_; }
  /// Switch on disabled, fault or not ready to switch on: the power stage is off.
  bool power_off() const noexcept;
  std::int32_t enable_position_pu() const noexcept { return enable_position_pu_; }
  std::int32_t target_pu() const noexcept { return target_pu_; }
  std::uint16_t controlword() const noexcept { return last_cw_; }
  std::uint8_t node() const noexcept { return node_; }

 private:
  enum class FaultStep : std::uint8_t { kPrepare, kAssert };

  void observe(const DriveStatusSample& status, std::int64_t now_ns) noexcept;
  std::uint16_t enable_cw(const DriveStatusSample& status, std::int64_t now_ns) noexcept;
  std::uint16_t fault_reset_cw(std::int64_t now_ns) noexcept;
  std::uint16_t disable_cw(std::int64_t now_ns) noexcept;
  std::uint16_t quick_stop_cw() const noexcept;
  std::uint16_t quick_stop_wait_cw(std::int64_t now_ns) const noexcept;
  void fail(EventKind kind, std::int64_t now_ns) noexcept;

  std::uint8_t node_;
  DriveCommanderConfig config_;
  EventLog& events_;

  DriveGoal goal_ = DriveGoal::kDisabled;
  DriveState state_ = DriveState::kUnknown;
  std::uint16_t statusword_ = 0;
  std::uint64_t last_count_ = 0;
  std::int64_t state_since_ns_ = 0;     ///< the observed state last changed
  std::int64_t progress_since_ns_ = 0;  ///< enable: last state change or request
  bool enabled_ = false;
  bool failed_ = false;
  bool frozen_ = false;
  std::int32_t enable_position_pu_ = 0;
  std::int32_t target_pu_ = 0;
  std::uint16_t last_cw_ = kCwDisableVoltage;
  // fault reset
  FaultStep fault_step_ = FaultStep::kPrepare;
  bool prepare_sent_ = false;
  std::int64_t assert_since_ns_ = 0;
  int attempts_ = 0;
  // disable
  bool disable_pending_ = false;
  bool disable_forced_ = false;
  std::int64_t disable_requested_ns_ = 0;
};

}  // namespace zenith::ctl::canopen
