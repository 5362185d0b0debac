// Motor encoder: truncating quantisation, multi-turn counts, zero offset.
#include "plant/sensors/motor_encoder.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <stdexcept>

namespace zenith::plant {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

TEST(MotorEncoder, CountsTruncateAndSpanTurns) {
  const MotorEncoder enc({4096, 0.0});
  const double lsb = kTwoPi / 4096;
  EXPECT_EQ(enc.counts(0.0), 0);
  EXPECT_EQ(enc.counts(0.99 * lsb), 0);
  EXPECT_EQ(enc.counts(1.01 * lsb), 1);
  EXPECT_EQ(enc.counts(-0.01 * lsb), -1);
  EXPECT_EQ(enc.counts(3.0 * kTwoPi + 0.5 * lsb), 3 * 4096);
  EXPECT_DOUBLE_EQ(enc.angle_rad(4096), kTwoPi);
}

TEST(MotorEncoder, ReadIsWithinOneCountBelowTheTruth) {
  const MotorEncoder enc({1u << 20, 0.0});
  for (double a = -50.0; a < 50.0; a += 0.37) {
    const double read = enc.read_rad(a);
    EXPECT_LE(read, a + 1e-12);
    EXPECT_GT(read, a - enc.lsb_rad() - 1e-12);
  }
}

TEST(MotorEncoder, ZeroOffsetShiftsTheReading) {
  const MotorEncoder plain({1u << 20, 0.0});
  const MotorEncoder offset({1u << 20, 0.25});
  EXPECT_NEAR(offset.read_rad(1.0) - plain.read_rad(1.0), 0.25, 2.0 * plain.lsb_rad());
}

TEST(MotorEncoder, RejectsBadParameters) {
  EXPECT_THROW(MotorEncoder({2, 0.0}), std::invalid_argument);
  EXPECT_THROW(MotorEncoder({4096, std::numeric_limits<double>::infinity()}),
               std::invalid_argument);
}

}  // namespace
}  // namespace zenith::plant
