#include "can_frames/sim/frame_timing.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace zenith::can::sim {
namespace {

CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes,
               std::uint8_t flags = 0) {
  CanFrame f;
  f.id = id;
  f.flags = flags;
  f.len = static_cast<std::uint8_t>(bytes.size());
  std::copy(bytes.begin(), bytes.end(), f.data.begin());
  return f;
}

// Reference bit counts from an independent bit-level model of ISO 11898-1 (a short Python
// script, kept in docs/can-bus.md), stuffing and the 3-bit intermission included.
TEST(FrameTiming, BitCountsMatchTheReferenceModel) {
  EXPECT_EQ(frame_bits(frame(0x123, {0x01, 0x02})), 67);
  EXPECT_EQ(frame_bits(frame(0x000, {0, 0, 0, 0, 0, 0, 0, 0})), 127);
  EXPECT_EQ(frame_bits(frame(0x7FF, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF})), 126);
  EXPECT_EQ(frame_bits(frame(0x080, {0x05})), 58);
  EXPECT_EQ(frame_bits(frame(0x185, {0x45, 0x23, 0x01, 0x00})), 81);
  EXPECT_EQ(frame_bits(frame(0x12345678, {0xDE, 0xAD}, kFlagExtended)), 84);
  CanFrame rtr = frame(0x701, {}, kFlagRtr);
  EXPECT_EQ(frame_bits(rtr), 49);
}

TEST(FrameTiming, StuffingStaysWithinItsBounds) {
  for (std::uint32_t id = 0; id <= 0x7FF; id += 37) {
    for (int len = 0; len <= 8; ++len) {
      CanFrame f;
      f.id = id;
      f.len = static_cast<std::uint8_t>(len);
      for (int i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(id * 7 + i * 31);
      const int unstuffed = 34 + 8 * len + 13;
      const int bits = frame_bits(f);
      EXPECT_GE(bits, unstuffed);
      EXPECT_LE(bits, unstuffed + (34 + 8 * len - 1) / 4);
    }
  }
}

// The frame bit by bit, as ISO 11898-1 lays it out: what the table-driven frame_bits must agree
// with on every frame.
int bit_serial_frame_bits(const CanFrame& f) {
  std::vector<std::uint8_t> bits;
  const auto push = [&](std::uint32_t value, int width) {
    for (int b = width - 1; b >= 0; --b)
      bits.push_back(static_cast<std::uint8_t>((value >> b) & 1u));
  };
  const bool rtr = (f.flags & kFlagRtr) != 0;
  push(0, 1);
  if (f.flags & kFlagExtended) {
    push((f.id >> 18) & 0x7FF, 11);
    push(1, 1);
    push(1, 1);
    push(f.id & 0x3FFFF, 18);
    push(rtr ? 1 : 0, 1);
    push(0, 2);
  } else {
    push(f.id & 0x7FF, 11);
    push(rtr ? 1 : 0, 1);
    push(0, 2);
  }
  push(f.len > 8 ? 8 : f.len, 4);
  for (int i = 0; i < (rtr ? 0 : std::min<int>(f.len, 8)); ++i) push(f.data[i], 8);
  push(crc15(bits.data(), static_cast<int>(bits.size())), 15);
  int stuffed = 0, run = 0, last = -1;
  for (const std::uint8_t bit : bits) {
    run = bit == last ? run + 1 : 1;
    last = bit;
    if (run == 5) {  // the stuff bit, the complement, starts the next run
      ++stuffed;
      last = 1 - last;
      run = 1;
    }
  }
  return static_cast<int>(bits.size()) + stuffed + 13;
}

TEST(FrameTiming, TheTablesAgreeWithTheBitSerialRulesOnEveryKindOfFrame) {
  std::uint32_t x = 12345;
  const auto next = [&] { return x = x * 1103515245u + 12345u; };
  int checked = 0;
  for (int k = 0; k < 20000; ++k) {
    CanFrame f;
    const std::uint32_t r = next();
    f.flags = static_cast<std::uint8_t>((r & 1u ? kFlagExtended : 0) | (r & 6u ? 0 : kFlagRtr));
    f.id = next() & (f.flags & kFlagExtended ? 0x1FFFFFFFu : 0x7FFu);
    f.len = static_cast<std::uint8_t>(next() % 9);
    // Runs of equal bits are what stuffing is about: bytes of all zeros and all ones often.
    for (int i = 0; i < 8; ++i) {
      const std::uint32_t b = next();
      f.data[i] = static_cast<std::uint8_t>(b % 3 == 0 ? 0x00 : b % 3 == 1 ? 0xFF : b >> 9);
    }
    ASSERT_EQ(frame_bits(f), bit_serial_frame_bits(f))
        << "id 0x" << std::hex << f.id << " flags " << int{f.flags} << " len " << int{f.len};
    ++checked;
  }
  EXPECT_EQ(checked, 20000);
}

TEST(FrameTiming, Crc15OfKnownBits) {
  // The CRC of the bits of SOF + id 0x123 + control + data 01 02, from the same reference model.
  const std::uint8_t bits[] = {0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 0, 0, 0, 0, 1,
                               0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1, 0};
  EXPECT_EQ(crc15(bits, static_cast<int>(sizeof(bits))), 27134);
}

TEST(FrameTiming, DurationAtBitrate) {
  EXPECT_EQ(bits_to_ns(111, 1'000'000), 111'000);
  EXPECT_EQ(bits_to_ns(111, 500'000), 222'000);
  EXPECT_EQ(bits_to_ns(1, 3'000'000), 334);  // rounded up
}

}  // namespace
}  // namespace zenith::can::sim
