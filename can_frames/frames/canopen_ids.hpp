// CANopen identifiers (CiA 301 predefined connection set, 11-bit): a 4-bit function code in
// bits 10..7 and the node id in bits 6..0. Node-addressed frames use id = base + node.
#pragma once

#include <cstdint>

namespace zenith::can {

inline constexpr std::uint8_t kMinNodeId = 1;
inline constexpr std::uint8_t kMaxNodeId = 127;
inline constexpr std::uint32_t kFunctionCodeMask = 0x780;
inline constexpr std::uint32_t kNodeIdMask = 0x07F;

/// Identifier bases of the frames Zenith uses (DESIGN.md §5).
inline constexpr std::uint16_t kIdNmt = 0x000;
inline constexpr std::uint16_t kIdSync = 0x080;
inline constexpr std::uint16_t kIdEmcyBase = 0x080;  ///< + node; node 0 is SYNC
inline constexpr std::uint16_t kIdTpdo1Base = 0x180;
inline constexpr std::uint16_t kIdRpdo1Base = 0x200;
inline constexpr std::uint16_t kIdTpdo2Base = 0x280;
inline constexpr std::uint16_t kIdSdoServerToClientBase = 0x580;  ///< SDO response (tx SDO)
inline constexpr std::uint16_t kIdSdoClientToServerBase = 0x600;  ///< SDO request (rx SDO)
inline constexpr std::uint16_t kIdHeartbeatBase = 0x700;

constexpr bool is_node_id(unsigned node) noexcept {
  return node >= kMinNodeId && node <= kMaxNodeId;
}
constexpr std::uint16_t function_code_of(std::uint32_t id) noexcept {
  return static_cast<std::uint16_t>(id & kFunctionCodeMask);
}
constexpr std::uint8_t node_of(std::uint32_t id) noexcept {
  return static_cast<std::uint8_t>(id & kNodeIdMask);
}

}  // namespace zenith::can
