// CiA 402 device control as the master sees it: the drive state read from the statusword (all
// eight states, plus patterns the profile does not define) and the controlwords it sends. The
// controller keeps its own copy of the statusword and controlword coding rather than the plant's,
// so that a mistake on one side is caught by the other; the states' names and numbers are the DDS
// contract's (tools/dds/contract/cia402_state.hpp), shared by both.
#pragma once

#include <cstdint>
#include <string_view>

#include "tools/dds/contract/cia402_state.hpp"

namespace zenith::ctl::canopen {

/// The drive state, the DDS contract's one enumeration (kUnknown before any statusword, kInvalid
/// for a pattern that is none), so that AcuTelemetry.drive_state means what PlantTruth says.
using DriveState = dds::contract::Cia402State;
using dds::contract::to_string;

/// CiA 402 statusword coding (bits 6, 5, 3..0; x = don't care):
///   x0xx 0000 not ready to switch on     x01x 0111 operation enabled
///   x1xx 0000 switch on disabled         x00x 0111 quick stop active
///   x01x 0001 ready to switch on         x0xx 1111 fault reaction active
///   x01x 0011 switched on                x0xx 1000 fault
constexpr DriveState decode_drive_state(std::uint16_t statusword) noexcept {
  const unsigned low4_sod = statusword & 0x4Fu;  // bits 6, 3..0
  const unsigned low_qs = statusword & 0x6Fu;    // bits 6, 5, 3..0
  if (low4_sod == 0x00) return DriveState::kNotReadyToSwitchOn;
  if (low4_sod == 0x40) return DriveState::kSwitchOnDisabled;
  if (low_qs == 0x21) return DriveState::kReadyToSwitchOn;
  if (low_qs == 0x23) return DriveState::kSwitchedOn;
  if (low_qs == 0x27) return DriveState::kOperationEnabled;
  if (low_qs == 0x07) return DriveState::kQuickStopActive;
  if (low4_sod == 0x0F) return DriveState::kFaultReactionActive;
  if (low4_sod == 0x08) return DriveState::kFault;
  return DriveState::kInvalid;
}

/// Statusword bits besides the state.
inline constexpr std::uint16_t kSwVoltageEnabled = 1u << 4;
inline constexpr std::uint16_t kSwWarning = 1u << 7;
inline constexpr std::uint16_t kSwRemote = 1u << 9;  ///< 0: the controlword is not processed
inline constexpr std::uint16_t kSwTargetReached = 1u << 10;
inline constexpr std::uint16_t kSwInternalLimitActive = 1u << 11;
inline constexpr std::uint16_t kSwCspFollowsCommand = 1u << 12;
inline constexpr std::uint16_t kSwCspFollowingError = 1u << 13;

/// Controlwords the master sends (bits 0 switch on, 1 enable voltage, 2 quick stop (low
/// active), 3 enable operation, 7 fault reset).
inline constexpr std::uint16_t kCwDisableVoltage = 0x0000;
inline constexpr std::uint16_t kCwQuickStop = 0x0002;
inline constexpr std::uint16_t kCwShutdown = 0x0006;
inline constexpr std::uint16_t kCwSwitchOn = 0x0007;  ///< also "disable operation"
inline constexpr std::uint16_t kCwEnableOperation = 0x000F;
inline constexpr std::uint16_t kCwFaultReset = 0x0080;  ///< acts on the rising edge of bit 7

}  // namespace zenith::ctl::canopen
