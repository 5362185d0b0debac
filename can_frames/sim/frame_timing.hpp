// How long a frame occupies the bus: the exact number of bits of a classic CAN frame on the
// wire, including the stuff bits the controller inserts after five equal bits, the CRC, the
// delimiters, ACK, end of frame and the 3-bit intermission. The built-in bus uses it so that a
// frame takes its real time at the configured bitrate, and bus load is right.
#pragma once

#include <cstdint>

#include "can_frames/bus/can_frame.hpp"

namespace zenith::can::sim {

/// CRC-15 of CAN (polynomial 0x4599) over `count` bits, most significant first.
std::uint16_t crc15(const std::uint8_t* bits, int count) noexcept;

/// Bits on the wire for a data or remote frame (standard or extended), stuffing included,
/// intermission included. Error frames count as 14 bits (6 flag + 8 delimiter, no intermission
/// modelled separately).
int frame_bits(const CanFrame& frame) noexcept;

/// Duration of `bits` at `bitrate_bps`, ns (rounded up).
std::int64_t bits_to_ns(int bits, std::int64_t bitrate_bps) noexcept;

/// Arbitration order: lower wins. Standard and extended compare on the 11 base bits; at a tie
/// the standard frame wins (its IDE bit is dominant); then the remaining 18 bits.
constexpr int arbitration_key(const CanFrame& f) noexcept {
  if (f.flags & kFlagExtended) {
    return static_cast<int>(((f.id >> 18) & 0x7FF) << 19 | 1u << 18 | (f.id & 0x3FFFF));
  }
  return static_cast<int>((f.id & 0x7FF) << 19);
}

}  // namespace zenith::can::sim
