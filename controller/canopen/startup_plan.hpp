// The SDO steps that configure each node at start-up (docs/controller-canopen.md has them as a
// table). Step 0 of every list reads the device type: it doubles as the probe of a node that
// was already up. The producer heartbeat is written last, so that the consumer is armed exactly
// when the node's configuration is complete.
#pragma once

#include <cstdint>

#include "controller/canopen/config_step.hpp"
#include "controller/canopen/master_config.hpp"

namespace zenith::ctl::canopen {

inline constexpr std::uint16_t kProfileDrive = 402;    ///< CiA 402, 0x1000 bits 0..15
inline constexpr std::uint16_t kProfileEncoder = 406;  ///< CiA 406
inline constexpr std::int8_t kModeCsp = 8;             ///< 0x6060 cyclic synchronous position
/// COB-ID bits compared: bit 31 (PDO valid) and the 11-bit id; bit 30 (RTR) is the node's choice.
inline constexpr std::uint32_t kCobIdCheckMask = 0x800007FF;

StepList drive_steps(const StartupConfig& config, std::uint8_t node);
StepList encoder_steps(const StartupConfig& config, std::uint8_t node,
                       std::uint32_t expected_counts_per_rev);

}  // namespace zenith::ctl::canopen
