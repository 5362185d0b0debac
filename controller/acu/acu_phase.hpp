// The ACU's state as reported (AcuStatus.state) and the faults it reports beside the
// supervisor's (AcuStatus.faults: bits 0..7 are supervision FaultCode, the rest below).
#pragma once

#include <cstdint>
#include <string_view>

#include "controller/control/command.hpp"

namespace zenith::ctl {

enum class AcuPhase : std::uint8_t {
  kInit,      ///< network start-up (also while retrying after a failed one)
  kStandby,   ///< network up, drives disabled or being enabled
  kTracking,  ///< drives enabled, the reference moving
  kHolding,   ///< drives enabled, the reference still
  kFault,     ///< a fault latched; recovery through fault reset
  kStopped,   ///< stopped by command or at shutdown; drives disabled
};

std::string_view to_string(AcuPhase phase) noexcept;

/// The state the control law's command table is checked against.
AcuState validation_state(AcuPhase phase) noexcept;

/// ACU-level faults, after the supervisor's eight codes.
inline constexpr std::uint32_t kFaultStartupFailed = 1u << 8;  ///< network start-up failed
/// A drive left operation enabled without being asked, or its enable sequence failed.
inline constexpr std::uint32_t kFaultDriveNotEnabled = 1u << 9;
/// Another node sent on the drives' RPDO COB-IDs: a second master (canopen::ForeignRpdos).
inline constexpr std::uint32_t kFaultForeignRpdo = 1u << 10;

/// Names of the bits of an AcuStatus.faults mask, comma-separated, into `out` (truncated).
void fault_mask_text(std::uint32_t mask, char* out, std::size_t size) noexcept;

}  // namespace zenith::ctl
