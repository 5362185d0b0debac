// The text form of one classic CAN frame, as can-utils writes and reads it (lib.c's
// sprint_canframe / parse_canframe; candump -L logs, cansend arguments):
//
//   123#DEADBEEF        standard id: exactly 3 hex digits, data as hex byte pairs
//   12345678#DEADBEEF   extended id: exactly 8 hex digits (29 bits)
//   123#DE.AD.BE.EF     data bytes optionally separated by single '.'
//   123#                no data (len 0)
//   123#R   123#R5      remote request, with an optional length digit 0..8
//   20000080#00...      error frame: 8 digits with the error flag 0x20000000; the rest of the
//                       id is the error class (linux/can/error.h), the data its details
//   123#1122334455667788_C   8 bytes with a raw DLC 9..F (len8_dlc): accepted, DLC dropped
//
// CAN FD (`123##1...`) and CAN XL forms are rejected: Zenith's bus is classic CAN only.
// Hex digits may be upper or lower case on input; output is upper case, as candump's.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>

#include "can_frames/bus/can_frame.hpp"

namespace zenith::can {

/// The error-frame flag of the text form (CAN_ERR_FLAG in linux/can.h).
inline constexpr std::uint32_t kTextErrorFlag = 0x20000000;

/// Longest text: an error frame with 8 bytes, "20000080#" + 16 hex digits.
inline constexpr std::size_t kMaxFrameTextLength = 25;

/// A formatted frame without allocation: `view()` is valid while the object lives.
struct FrameText {
  std::array<char, kMaxFrameTextLength> chars{};
  std::size_t size = 0;
  std::string_view view() const noexcept { return {chars.data(), size}; }
};

/// Formats like candump: "185#45230100", "1ABCDEF0#", "123#R5", "20000080#0000000000000000".
/// A valid frame (is_valid) round-trips through parse_frame; an invalid one is clamped the way
/// candump clamps it (id masked to 11/29 bits, len to 8). Error frames ignore kFlagRtr.
FrameText format_frame_text(const CanFrame& frame) noexcept;
std::string format_frame(const CanFrame& frame);

/// Parses the whole of `text` (no surrounding blanks) into `frame`. On failure returns false,
/// leaves `frame` untouched and, if `error` is set, says what is wrong and where (1-based
/// column), e.g. "data byte 3: 'G' (column 10) is not a hex digit".
bool parse_frame(std::string_view text, CanFrame& frame, std::string* error);

}  // namespace zenith::can
