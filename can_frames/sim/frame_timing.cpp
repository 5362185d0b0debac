#include "can_frames/sim/frame_timing.hpp"

#include <array>

namespace zenith::can::sim {
namespace {

// The daemon times every frame, so this is on its per-frame path: the bits go into one
// 128-bit word, the CRC and the stuffing take 8 bits a step (a table; a state table).
// Both tables are generated from the bit-serial rules below, which crc15() keeps as written.
__extension__ using Bits128 = unsigned __int128;

constexpr std::uint16_t crc_step(std::uint16_t crc, unsigned bit) noexcept {
  const unsigned next = (bit ^ (crc >> 14)) & 1u;
  crc = static_cast<std::uint16_t>((crc << 1) & 0x7FFF);
  return next ? static_cast<std::uint16_t>(crc ^ 0x4599) : crc;
}

// CRC of 8 bits MSB first: crc' = (crc << 8) ^ T[(crc >> 7) ^ byte] (mod 2^15).
constexpr std::array<std::uint16_t, 256> kCrcTable = [] {
  std::array<std::uint16_t, 256> t{};
  for (unsigned i = 0; i < 256; ++i) {
    std::uint16_t crc = static_cast<std::uint16_t>(i << 7);
    for (int b = 0; b < 8; ++b) crc = crc_step(crc, 0);
    t[i] = crc;
  }
  return t;
}();

// Stuffing: after five equal bits the transmitter inserts the complement, which itself starts
// the next run. The state of a run: 0 before the first bit, else 1 + 4·last + (run − 1) for a
// run of 1..4 equal bits.
struct Run {
  int last = 2, length = 0, stuffed = 0;
  constexpr explicit Run(int state)
      : last(state == 0 ? 2 : (state - 1) / 4), length(state == 0 ? 0 : (state - 1) % 4 + 1) {}
  constexpr void add(int bit) {
    length = bit == last ? length + 1 : 1;
    last = bit;
    if (length == 5) {
      ++stuffed;
      last = 1 - last;
      length = 1;
    }
  }
  constexpr int state() const { return 1 + 4 * last + length - 1; }
};

struct StuffStep {
  std::uint8_t state, stuffed;
};
// A step of `width` bits from each state.
template <int width>
constexpr std::array<std::array<StuffStep, 1u << width>, 9> stuff_table() {
  std::array<std::array<StuffStep, 1u << width>, 9> t{};
  for (int state = 0; state < 9; ++state) {
    for (unsigned chunk = 0; chunk < (1u << width); ++chunk) {
      Run run(state);
      for (int b = width - 1; b >= 0; --b) run.add(static_cast<int>((chunk >> b) & 1u));
      t[state][chunk] = {static_cast<std::uint8_t>(run.state()),
                         static_cast<std::uint8_t>(run.stuffed)};
    }
  }
  return t;
}
constexpr auto kStuffByte = stuff_table<8>();
constexpr auto kStuffNibble = stuff_table<4>();

struct BitString {
  Bits128 bits = 0;
  int count = 0;
  void push(std::uint32_t value, int width) noexcept {
    bits = (bits << width) | value;
    count += width;
  }
  // The bits from the first pushed on, at the top of the word: each step takes the top bits and
  // shifts by a constant (a variable 128-bit shift per step cost a third of the time).
  Bits128 aligned() const noexcept { return bits << (128 - count); }
  std::uint16_t crc() const noexcept {
    std::uint16_t crc = 0;
    Bits128 a = aligned();
    int left = count;
    for (; left >= 8; left -= 8, a <<= 8) {
      const unsigned byte = static_cast<unsigned>(a >> 120);
      crc =
          static_cast<std::uint16_t>(((crc << 8) ^ kCrcTable[((crc >> 7) ^ byte) & 0xFF]) & 0x7FFF);
    }
    for (; left > 0; --left, a <<= 1) crc = crc_step(crc, static_cast<unsigned>(a >> 127));
    return crc;
  }
  int stuff_bits() const noexcept {
    int stuffed = 0, state = 0, left = count;
    Bits128 a = aligned();
    for (; left >= 8; left -= 8, a <<= 8) {
      const StuffStep s = kStuffByte[state][static_cast<unsigned>(a >> 120)];
      state = s.state;
      stuffed += s.stuffed;
    }
    if (left >= 4) {
      const StuffStep s = kStuffNibble[state][static_cast<unsigned>(a >> 124)];
      state = s.state;
      stuffed += s.stuffed;
      left -= 4;
      a <<= 4;
    }
    Run tail(state);  // the last 0..3 bits, one at a time
    for (; left > 0; --left, a <<= 1) tail.add(static_cast<int>(a >> 127));
    return stuffed + tail.stuffed;
  }
};

}  // namespace

std::uint16_t crc15(const std::uint8_t* bits, int count) noexcept {
  std::uint16_t crc = 0;
  for (int i = 0; i < count; ++i) crc = crc_step(crc, bits[i]);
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
  s.push(s.crc(), 15);
  // Stuffed region SOF..CRC, then CRC delimiter, ACK slot and delimiter, 7 EOF, 3 intermission.
  return s.count + s.stuff_bits() + 1 + 2 + 7 + 3;
}

std::int64_t bits_to_ns(int bits, std::int64_t bitrate_bps) noexcept {
  return (static_cast<std::int64_t>(bits) * 1'000'000'000 + bitrate_bps - 1) / bitrate_bps;
}

}  // namespace zenith::can::sim
