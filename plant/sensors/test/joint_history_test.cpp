// The joint-angle history: interpolation in time, clamping at both ends, ring overflow.
#include "plant/sensors/joint_history.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace zenith::plant {
namespace {

TEST(JointHistory, EmptyGivesNaN) {
  const JointHistory h;
  EXPECT_TRUE(h.empty());
  EXPECT_TRUE(std::isnan(h.angle_rad(0, 0)));
}

TEST(JointHistory, InterpolatesLinearlyBetweenSamples) {
  JointHistory h;
  h.push(1'000'000, {0.0, 1.0, 2.0});
  h.push(2'000'000, {1.0, 3.0, 2.0});
  EXPECT_DOUBLE_EQ(h.angle_rad(0, 1'250'000), 0.25);
  EXPECT_DOUBLE_EQ(h.angle_rad(1, 1'500'000), 2.0);
  EXPECT_DOUBLE_EQ(h.angle_rad(2, 1'700'000), 2.0);
  EXPECT_DOUBLE_EQ(h.angle_rad(0, 2'000'000), 1.0);
  EXPECT_DOUBLE_EQ(h.angle_rad(0, 1'000'000), 0.0);
}

TEST(JointHistory, ClampsOutsideTheStoredSpan) {
  JointHistory h;
  h.push(10, {1.0, 1.0, 1.0});
  h.push(20, {2.0, 2.0, 2.0});
  EXPECT_DOUBLE_EQ(h.angle_rad(0, 0), 1.0);    // older than the oldest
  EXPECT_DOUBLE_EQ(h.angle_rad(0, 999), 2.0);  // newer than the newest: no extrapolation
  EXPECT_TRUE(std::isnan(h.angle_rad(3, 15)));
}

TEST(JointHistory, SameTimeReplacesTheNewest) {
  JointHistory h;
  h.push(10, {1.0, 1.0, 1.0});
  h.push(10, {5.0, 5.0, 5.0});
  EXPECT_EQ(h.size(), 1u);
  EXPECT_DOUBLE_EQ(h.angle_rad(0, 10), 5.0);
}

TEST(JointHistory, DropsTheOldestWhenFull) {
  JointHistory h;
  const auto n = static_cast<std::int64_t>(JointHistory::kCapacity);
  for (std::int64_t k = 0; k < n + 10; ++k) {
    const double v = static_cast<double>(k);
    h.push(k * 1000, {v, v, v});
  }
  EXPECT_EQ(h.size(), JointHistory::kCapacity);
  EXPECT_EQ(h.oldest_ns(), 10 * 1000);
  EXPECT_EQ(h.newest_ns(), (n + 9) * 1000);
  EXPECT_DOUBLE_EQ(h.angle_rad(1, 0), 10.0);  // clamped to the oldest kept
  EXPECT_DOUBLE_EQ(h.angle_rad(1, 100'500), 100.5);
}

}  // namespace
}  // namespace zenith::plant
