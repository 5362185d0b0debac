// A CiA 402 servo drive in cyclic synchronous position mode (mode 8, the lower joints α):
// RPDO1 controlword + target position, a target received before a SYNC takes effect at that
// SYNC; TPDO1 statusword + position actual and TPDO2 velocity actual + following error on every
// SYNC. RPDO timeout, following error and injected faults as in docs/plant-canopen.md.
#pragma once

#include <array>
#include <cstdint>

#include "plant/canopen/cia402_state_machine.hpp"
#include "plant/canopen/drive_io.hpp"
#include "plant/canopen/slave_node.hpp"

namespace zenith::plant::canopen {

/// 0x1000: profile 402, additional information 2 = servo drive.
inline constexpr std::uint32_t kDriveDeviceType = 0x00020192;
inline constexpr std::int8_t kModeCyclicSynchronousPosition = 8;
/// 0x6065 value that switches following error monitoring off (CiA 402).
inline constexpr std::uint32_t kFollowingErrorWindowOff = 0xFFFFFFFF;

/// EMCY codes the drive produces itself (CiA 301 / CiA 402).
inline constexpr std::uint16_t kEmcyCommunication = 0x8100;      ///< 0x6007 option 1 (fault)
inline constexpr std::uint16_t kEmcyPdoLengthError = 0x8210;     ///< RPDO too short: not processed
inline constexpr std::uint16_t kEmcyPdoLengthExceeded = 0x8220;  ///< RPDO too long: not processed
inline constexpr std::uint16_t kEmcyRpdoTimeout = 0x8250;
inline constexpr std::uint16_t kEmcyFollowingError = 0x8611;

struct DriveConfig {
  std::uint8_t node_id = 1;
  NodeIdentity identity{kZenithVendorId, 402, 0x00010000, 0};
  std::uint16_t heartbeat_ms = 0;
  double clock_drift_ppm = 0.0;
  std::uint32_t following_error_window_pu = 8192;  ///< 0x6065 (1/128 rev at 2^20 pu/rev)
  std::uint16_t following_error_timeout_ms = 50;   ///< 0x6066
  std::int16_t quick_stop_option_code = 2;         ///< 0x605A, 0..8
  std::int16_t fault_reaction_option_code = 2;     ///< 0x605E, 0..2
  std::int16_t abort_connection_option_code = 1;   ///< 0x6007, 0..3
  std::uint16_t rpdo_timeout_ms = 0;               ///< 0x1400:05; 0: no RPDO timeout
};

class DriveNode final : public SlaveNode {
 public:
  /// Throws std::invalid_argument for a bad node id or option code.
  explicit DriveNode(const DriveConfig& config);

  /// What the physics must do now.
  const DriveDemand& demand() const noexcept { return demand_; }
  /// The physics' state; call before on_frame with a SYNC. A standstill completes a quick stop
  /// (options 1..4) or a fault reaction at once.
  void set_feedback(const DriveFeedback& feedback) noexcept;
  const DriveFeedback& feedback() const noexcept { return feedback_; }

  DriveState drive_state() const noexcept { return state_machine_.state(); }
  std::uint16_t statusword() const noexcept;

  /// A device fault with its CiA 402 error code (e.g. 0x2310 over-current, 0x7121 motor
  /// blocked): EMCY, fault reaction active, fault. Fault reset (bit 7 rising) clears it.
  void inject_fault(std::uint16_t error_code, std::int64_t now_ns, FrameSink& out,
                    const std::array<std::uint8_t, 5>& manufacturer_data = {}) noexcept;
  /// Statusword bit 7.
  void set_warning(bool warning) noexcept { warning_ = warning; }

 private:
  void on_nmt_transition(can::NmtState from, can::NmtState to, std::int64_t now_ns,
                         FrameSink& out) noexcept override;
  void on_reset_application(std::int64_t now_ns) noexcept override;
  void on_reset_communication(std::int64_t now_ns) noexcept override;
  void on_power_off() noexcept override;
  void on_sync(const can::TimedFrame& sync, FrameSink& out) noexcept override;
  void on_other_frame(const can::TimedFrame& frame, FrameSink& out) noexcept override;
  std::int64_t next_profile_deadline_ns() const noexcept override;
  void run_profile_deadline(std::int64_t due_ns, FrameSink& out) noexcept override;
  std::uint32_t check_write(const ObjectEntry& entry, std::uint32_t value) noexcept override;
  void after_write(const ObjectEntry& entry, std::int64_t now_ns, FrameSink& out) noexcept override;
  void before_read(ObjectEntry& entry, std::int64_t now_ns) noexcept override;
  bool transmission_type_supported(std::uint16_t comm_index,
                                   std::uint8_t type) const noexcept override;

  void receive_rpdo(const can::TimedFrame& frame, FrameSink& out) noexcept;
  void apply_controlword(std::uint16_t controlword, std::int64_t now_ns, FrameSink& out) noexcept;
  void enter_fault(std::uint16_t error_code, std::int64_t now_ns, FrameSink& out,
                   const std::array<std::uint8_t, 5>& manufacturer_data) noexcept;
  /// After any state machine step: hold position on enabling, refresh the demand.
  void state_changed(DriveState before, std::int64_t now_ns) noexcept;
  void monitor_following_error(std::int64_t now_ns, FrameSink& out) noexcept;
  void send_tpdo_on_sync(const PdoParameters& pdo, unsigned& syncs, const can::CanFrame& frame,
                         std::int64_t now_ns, FrameSink& out) noexcept;
  std::int16_t quick_stop_option() const noexcept;
  std::int16_t fault_reaction_option() const noexcept;

  Cia402StateMachine state_machine_;
  DriveDemand demand_;
  DriveFeedback feedback_;
  PdoParameters rpdo1_;
  PdoParameters tpdo1_;
  PdoParameters tpdo2_;
  EntryHandle controlword_;
  EntryHandle mode_;
  EntryHandle target_;
  EntryHandle fe_window_;
  EntryHandle fe_timeout_ms_;
  EntryHandle quick_stop_option_;
  EntryHandle fault_reaction_option_;
  EntryHandle abort_connection_option_;
  bool target_pending_ = false;
  bool warning_ = false;
  bool following_error_ = false;  ///< statusword bit 13, latched until fault reset
  bool fe_exceeding_ = false;     ///< |following error| above the window
  std::int64_t fe_exceeding_since_ns_ = 0;
  std::int64_t rpdo_watch_start_ns_ = 0;  ///< last RPDO, or entering operation enabled
  unsigned tpdo1_syncs_ = 0;
  unsigned tpdo2_syncs_ = 0;
};

}  // namespace zenith::plant::canopen
