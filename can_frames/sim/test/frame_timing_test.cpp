#include "can_frames/sim/frame_timing.hpp"

#include <gtest/gtest.h>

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
