// Reading and writing one signal of the frame table in a frame's data: little-endian (Intel,
// DBC @1), start bit = the signal's least significant bit, bit 0 = LSB of data[0]. Reads never
// look past `len`; bytes beyond it read as zero.
#pragma once

#include <cstdint>

#include "can_frames/bus/can_frame.hpp"
#include "can_frames/frames/frame_spec.hpp"

namespace zenith::can {

/// The data bytes below `len` (at most 8) as one little-endian 64-bit word.
constexpr std::uint64_t payload_le(const CanFrame& frame) noexcept {
  const int n = frame.len < 8 ? frame.len : 8;
  std::uint64_t word = 0;
  for (int i = 0; i < n; ++i) word |= static_cast<std::uint64_t>(frame.data[i]) << (8 * i);
  return word;
}

constexpr std::uint64_t signal_mask(const SignalSpec& s) noexcept {
  return s.length_bits >= 64 ? ~0ull : (1ull << s.length_bits) - 1;
}

/// True when the whole signal lies within the frame's `len` bytes.
constexpr bool signal_present(const CanFrame& frame, const SignalSpec& s) noexcept {
  return s.start_bit + s.length_bits <= 8 * (frame.len < 8 ? frame.len : 8);
}

/// The signal's raw bits, unsigned.
constexpr std::uint64_t get_raw(const CanFrame& frame, const SignalSpec& s) noexcept {
  return (payload_le(frame) >> s.start_bit) & signal_mask(s);
}

/// The signal's raw value, sign-extended when the signal is signed.
constexpr std::int64_t get_value(const CanFrame& frame, const SignalSpec& s) noexcept {
  const std::uint64_t raw = get_raw(frame, s);
  if (!s.is_signed || s.length_bits >= 64) return static_cast<std::int64_t>(raw);
  const std::uint64_t sign = 1ull << (s.length_bits - 1);
  return static_cast<std::int64_t>((raw ^ sign) - sign);
}

/// Physical value: raw * scale + offset.
constexpr double get_physical(const CanFrame& frame, const SignalSpec& s) noexcept {
  return static_cast<double>(get_value(frame, s)) * s.scale + s.offset;
}

/// Writes the low length_bits of `raw` into the signal's bits of all 8 data bytes (whatever
/// `len` is: encoders set `len` themselves).
constexpr void put_raw(CanFrame& frame, const SignalSpec& s, std::uint64_t raw) noexcept {
  std::uint64_t word = 0;
  for (int i = 0; i < 8; ++i) word |= static_cast<std::uint64_t>(frame.data[i]) << (8 * i);
  const std::uint64_t mask = signal_mask(s) << s.start_bit;
  word = (word & ~mask) | ((raw << s.start_bit) & mask);
  for (int i = 0; i < 8; ++i) frame.data[i] = static_cast<std::uint8_t>(word >> (8 * i));
}

/// Writes a signed value in two's complement.
constexpr void put_value(CanFrame& frame, const SignalSpec& s, std::int64_t value) noexcept {
  put_raw(frame, s, static_cast<std::uint64_t>(value));
}

}  // namespace zenith::can
