// The CiA 402 device control state machine: controlword commands, the eight states, their
// statusword bits, and the transitions the drive makes on its own (quick stop completed, fault
// reaction completed). No time and no I/O: DriveNode feeds it. The states' names and numbers are
// the DDS contract's (tools/dds/contract/cia402_state.hpp); their statusword coding is the
// plant's own, written apart from the controller's.
#pragma once

#include <cstdint>
#include <string_view>

#include "tools/dds/contract/cia402_state.hpp"

namespace zenith::plant::canopen {

/// The drive state, the DDS contract's one enumeration (PlantTruth.drives[].cia402_state). The
/// model takes the eight states of the profile, never kUnknown or kInvalid (the master's views).
using DriveState = dds::contract::Cia402State;
using dds::contract::to_string;

/// Controlword bits (0x6040).
inline constexpr std::uint16_t kCwSwitchOn = 1u << 0;
inline constexpr std::uint16_t kCwEnableVoltage = 1u << 1;
inline constexpr std::uint16_t kCwQuickStop = 1u << 2;  ///< active low
inline constexpr std::uint16_t kCwEnableOperation = 1u << 3;
inline constexpr std::uint16_t kCwFaultReset = 1u << 7;
inline constexpr std::uint16_t kCwHalt = 1u << 8;

/// The usual controlwords of a master.
inline constexpr std::uint16_t kCwShutdown = 0x0006;
inline constexpr std::uint16_t kCwSwitchOnCmd = 0x0007;  ///< also "disable operation"
inline constexpr std::uint16_t kCwEnableOperationCmd = 0x000F;
inline constexpr std::uint16_t kCwDisableVoltage = 0x0000;
inline constexpr std::uint16_t kCwQuickStopCmd = 0x0002;
inline constexpr std::uint16_t kCwFaultResetCmd = 0x0080;

/// Statusword bits (0x6041).
inline constexpr std::uint16_t kSwReadyToSwitchOn = 1u << 0;
inline constexpr std::uint16_t kSwSwitchedOn = 1u << 1;
inline constexpr std::uint16_t kSwOperationEnabled = 1u << 2;
inline constexpr std::uint16_t kSwFault = 1u << 3;
inline constexpr std::uint16_t kSwVoltageEnabled = 1u << 4;
inline constexpr std::uint16_t kSwQuickStop = 1u << 5;  ///< active low: 0 while quick stopping
inline constexpr std::uint16_t kSwSwitchOnDisabled = 1u << 6;
inline constexpr std::uint16_t kSwWarning = 1u << 7;
inline constexpr std::uint16_t kSwRemote = 1u << 9;
inline constexpr std::uint16_t kSwTargetReached = 1u << 10;
inline constexpr std::uint16_t kSwInternalLimitActive = 1u << 11;
inline constexpr std::uint16_t kSwCspFollowsCommand = 1u << 12;  ///< CSP: drive follows target
inline constexpr std::uint16_t kSwCspFollowingError = 1u << 13;  ///< CSP: following error
/// The bits that code the state: 0..3, 5, 6.
inline constexpr std::uint16_t kSwStateMask = 0x006F;

/// The device control commands of CiA 402 (fault reset is an edge, handled apart).
enum class ControlCommand : std::uint8_t {
  kNone,             ///< bit 7 set, or a pattern CiA 402 does not define
  kShutdown,         ///< 0xxx x110
  kSwitchOn,         ///< 0xxx 0111, also "disable operation"
  kEnableOperation,  ///< 0xxx 1111, also "switch on + enable operation"
  kDisableVoltage,   ///< 0xxx xx0x
  kQuickStop,        ///< 0xxx x01x
};

ControlCommand decode_controlword(std::uint16_t controlword) noexcept;

/// Statusword bits 0..3, 5 and 6 of a state.
std::uint16_t state_bits(DriveState state) noexcept;
/// The state that statusword bits 0..3, 5, 6 show; kNotReadyToSwitchOn for a pattern that is none.
DriveState state_of_statusword(std::uint16_t statusword) noexcept;

class Cia402StateMachine {
 public:
  DriveState state() const noexcept { return state_; }

  /// Power on / reset application: not ready to switch on, then at once switch on disabled.
  void power_on() noexcept;
  /// Power off: not ready to switch on.
  void power_off() noexcept;

  /// A controlword from RPDO or SDO. quick_stop_option is 0x605A: 0 goes straight to switch on
  /// disabled, 1..4 decelerate then switch on disabled, 5..8 decelerate and stay in quick stop
  /// active (where enable operation returns to operation enabled). Returns true when bit 7 rose
  /// in Fault (fault reset: the caller clears the errors).
  bool apply_controlword(std::uint16_t controlword, std::int16_t quick_stop_option) noexcept;
  /// The quick stop of the Quick stop command, for the drive's own reasons (RPDO timeout).
  void quick_stop(std::int16_t quick_stop_option) noexcept;
  /// Disable voltage for the drive's own reasons (abort connection option 2).
  void disable_voltage() noexcept;
  /// A fault: fault reaction active while the power stage decelerates the motor
  /// (fault_reaction_option 1, 2), or fault at once (option 0, or the power stage off).
  void fault(std::int16_t fault_reaction_option) noexcept;
  /// The motor reached standstill: a quick stop with option 1..4 and a fault reaction complete.
  void standstill(std::int16_t quick_stop_option) noexcept;

  /// Power stage on (torque): operation enabled, quick stop active, fault reaction active.
  bool power_stage_on() const noexcept;

 private:
  void enter_quick_stop(std::int16_t quick_stop_option) noexcept;

  DriveState state_ = DriveState::kNotReadyToSwitchOn;
  bool fault_reset_bit_ = false;
};

}  // namespace zenith::plant::canopen
