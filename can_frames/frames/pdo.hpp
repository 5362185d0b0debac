// The process data objects of Zenith's nodes (DESIGN.md §5), fixed mappings:
//   encoder TPDO1 0x180 + node: position value 0x6004 (u32)                     CiA 406
//   drive RPDO1   0x200 + node: controlword 0x6040 (u16), target position 0x607A (i32)  CiA 402
//   drive TPDO1   0x180 + node: statusword 0x6041 (u16), position actual 0x6064 (i32)
//   drive TPDO2   0x280 + node: velocity actual 0x606C (i32), following error 0x60F4 (i32)
//   receiver TPDO1 0x180 + node: level 0x2100 (i16), C/N0 0x2101 (u16), status 0x2102 (u8),
//                                measurement counter 0x2103 (u8)                 manufacturer
// Encoder, drive and receiver TPDO1 share a function code; which one a frame is depends on the
// node (NodeMap, decode_any). The lengths are exact: CiA 301 has a receiver drop a PDO shorter than
// its mapping, and Zenith's mappings fill each PDO, so a longer one is also a wrong frame.
#pragma once

#include <cstdint>

#include "can_frames/bus/can_frame.hpp"
#include "can_frames/frames/decode_status.hpp"

namespace zenith::can {

struct EncoderPosition {
  std::uint8_t node = 0x11;
  std::uint32_t position_counts = 0;  ///< 0x6004, single-turn: 0 .. counts_per_rev - 1
  bool operator==(const EncoderPosition&) const = default;
};

struct DriveCommand {
  std::uint8_t node = 1;
  std::uint16_t controlword = 0;        ///< 0x6040
  std::int32_t target_position_pu = 0;  ///< 0x607A, drive position units
  bool operator==(const DriveCommand&) const = default;
};

struct DriveStatus {
  std::uint8_t node = 1;
  std::uint16_t statusword = 0;         ///< 0x6041
  std::int32_t position_actual_pu = 0;  ///< 0x6064
  bool operator==(const DriveStatus&) const = default;
};

struct DriveVelocity {
  std::uint8_t node = 1;
  std::int32_t velocity_actual_pu_s = 0;  ///< 0x606C, position units per second
  std::int32_t following_error_pu = 0;    ///< 0x60F4
  bool operator==(const DriveVelocity&) const = default;
};

/// The tracking receiver's measurement. Status 0x2102 is bits 0..2; bits 3..7 are zero.
/// (The counter sits after the node so that the struct has no padding byte inside.)
struct ReceiverLevel {
  std::uint8_t node = 0x21;
  std::uint8_t counter = 0;          ///< 0x2103, +1 per measurement, 255 then 0
  std::int16_t level_centi_dbm = 0;  ///< 0x2100, 0.01 dBm
  std::uint16_t cn0_centi_dbhz = 0;  ///< 0x2101, 0.01 dB-Hz
  bool locked = false;               ///< 0x2102 bit 0
  bool level_valid = false;          ///< 0x2102 bit 1: a whole averaging window since lock
  bool interference = false;         ///< 0x2102 bit 2
  bool operator==(const ReceiverLevel&) const = default;
};

/// 0x2102 of a measurement, and back.
constexpr std::uint8_t receiver_status_bits(const ReceiverLevel& r) noexcept {
  return static_cast<std::uint8_t>((r.locked ? 1 : 0) | (r.level_valid ? 2 : 0) |
                                   (r.interference ? 4 : 0));
}

/// len 4. Any node 1..127 on 0x180 + node decodes: the caller knows it is an encoder.
CanFrame encode(const EncoderPosition& position) noexcept;
DecodeResult decode(const CanFrame& frame, EncoderPosition& out) noexcept;

/// len 6.
CanFrame encode(const DriveCommand& command) noexcept;
DecodeResult decode(const CanFrame& frame, DriveCommand& out) noexcept;

/// len 6.
CanFrame encode(const DriveStatus& status) noexcept;
DecodeResult decode(const CanFrame& frame, DriveStatus& out) noexcept;

/// len 8.
CanFrame encode(const DriveVelocity& velocity) noexcept;
DecodeResult decode(const CanFrame& frame, DriveVelocity& out) noexcept;

/// len 6; status bits 3..7 set are kBadValue at byte 4.
CanFrame encode(const ReceiverLevel& level) noexcept;
DecodeResult decode(const CanFrame& frame, ReceiverLevel& out) noexcept;

}  // namespace zenith::can
