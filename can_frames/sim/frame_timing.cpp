#include "can_frames/sim/frame_timing.hpp"

#include <array>

namespace zenith::can::sim {
namespace {

struct BitString {
  std::array<std::uint8_t, 160> bits{};
  int count = 0;
  void push(std::uint32_t value, int width) noexcept {
    for (int i = width - 1; i >= 0; --i)
      bits[count++] = static_cast<std::uint8_t>((value >> i) & 1u);
  }
};

// Stuff bits needed for a bit string: after five equal bits the transmitter inserts the
// complement, which itself starts the next run.
int stuff_bits(const BitString& s) noexcept {
  int stuffed = 0, run = 0;
  std::uint8_t last = 2;
  for (int i = 0; i < s.count; ++i) {
    if (s.bits[i] == last) {
      ++run;
    } else {
      last = s.bits[i];
      run = 1;
    }
    if (run == 5) {
      ++stuffed;
      last = static_cast<std::uint8_t>(1 - last);
      run = 1;
    }
  }
  return stuffed;
}

}  // namespace

std::uint16_t crc15(const std::uint8_t* bits, int count) noexcept {
  std::uint16_t crc = 0;
  for (int i = 0; i < count; ++i) {
    const bool next = (bits[i] ^ (crc >> 14)) & 1u;
    crc = static_cast<std::uint16_t>((crc << 1) & 0x7FFF);
    if (next) crc ^= 0x4599;
  }
  return crc;
}

int frame_bits(const CanFrame& f) noexcept {
  if (f.flags & kFlagError) return 14;
  const bool rtr = f.flags & kFlagRtr;
  const int data_bytes = rtr ? 0 : (f.len > 8 ? 8 : f.len);
  BitString s;
  s.push(0, 1);  // SOF, dominant
  if (f.flags & kFlagExtended) {
    s.push((f.id >> 18) & 0x7FF, 11);  // base id
    s.push(1, 1);                      // SRR, recessive
    s.push(1, 1);                      // IDE, recessive
    s.push(f.id & 0x3FFFF, 18);        // id extension
    s.push(rtr ? 1 : 0, 1);
    s.push(0, 2);  // r1, r0
  } else {
    s.push(f.id & 0x7FF, 11);
    s.push(rtr ? 1 : 0, 1);
    s.push(0, 2);  // IDE, r0
  }
  s.push(f.len > 8 ? 8 : f.len, 4);
  for (int i = 0; i < data_bytes; ++i) s.push(f.data[i], 8);
  s.push(crc15(s.bits.data(), s.count), 15);
  // Stuffed region SOF..CRC, then CRC delimiter, ACK slot and delimiter, 7 EOF, 3 intermission.
  return s.count + stuff_bits(s) + 1 + 2 + 7 + 3;
}

std::int64_t bits_to_ns(int bits, std::int64_t bitrate_bps) noexcept {
  return (static_cast<std::int64_t>(bits) * 1'000'000'000 + bitrate_bps - 1) / bitrate_bps;
}

}  // namespace zenith::can::sim
