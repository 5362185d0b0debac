// The test double must behave as its header says, or the closed-loop tests prove nothing.
#include "controller/control/simple_mount_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace zenith::ctl {
namespace {

constexpr std::int64_t kCycle = 10'000'000;

SimpleMountModelParams ideal() {
  SimpleMountModelParams p;
  p.drive.backlash_rad = 0.0;
  p.beta_resolution_bits = 0;
  return p;
}

TEST(SimpleMountModel, TargetIsReachedTwoSyncsLaterAndRampsWithoutLag) {
  SimpleMountModel m(ideal());
  const JointAngles start{0.5, 0.6, 0.7};
  m.reset(start, 0);
  m.sync(0);
  // A ramp of 0.2 rad/s on every joint.
  for (int k = 1; k <= 300; ++k) {
    const MountReadings r = m.sync(k * kCycle);
    JointAngles target;
    for (int j = 0; j < 3; ++j) target[j] = start[j] + 0.2 * 0.01 * k;
    m.set_targets(target);
    if (k > 200) {
      // The drive is where the target of two cycles ago pointed: 0.2 rad/s × 20 ms behind the
      // newest target, and no further (velocity feedforward, no type-1 lag).
      for (int j = 0; j < 3; ++j) {
        EXPECT_NEAR(r.alpha_actual_rad[j], start[j] + 0.2 * 0.01 * (k - 2), 1e-7) << k;
      }
    }
  }
}

TEST(SimpleMountModel, BacklashHidesTheJointFromTheDrive) {
  SimpleMountModelParams p = ideal();
  p.drive.backlash_rad = 1e-3;
  SimpleMountModel m(p);
  m.reset({0.5, 0.5, 0.5}, 0);
  // Slow moves (1 mrad/s), so that the drive's own overshoot at a stop (v/(e·ω_n), 3e-6 rad
  // here) stays small against the gap of 1e-3 rad.
  double now_target = 0.5;
  std::int64_t t = 0;
  auto go = [&](double target) {
    while (std::abs(target - now_target) > 1e-12) {
      now_target += std::clamp(target - now_target, -1e-5, 1e-5);
      m.set_targets({now_target, 0.5, 0.5});
      m.sync(t += kCycle);
    }
    for (int k = 0; k < 50; ++k) m.sync(t += kCycle);
  };
  constexpr double kDriveOvershoot = 4e-6;
  go(0.51);  // forward: the joint trails by half the gap
  EXPECT_NEAR(m.joint_rad()[0], 0.51 - 5e-4, kDriveOvershoot);
  go(0.5096);  // back by less than the gap: the joint does not move
  EXPECT_NEAR(m.joint_rad()[0], 0.51 - 5e-4, kDriveOvershoot);
  go(0.505);  // back by more: it leads by half the gap
  EXPECT_NEAR(m.joint_rad()[0], 0.505 + 5e-4, kDriveOvershoot);
  EXPECT_NEAR(m.drive_rad()[0], 0.505, 1e-9);
}

TEST(SimpleMountModel, EncodersQuantiseLatchLateAndKeepTheirOwnClocks) {
  SimpleMountModelParams p;
  p.drive.backlash_rad = 0.0;
  p.drive_zero_offset_rad = {1e-3, 0.0, 0.0};
  p.beta_offset_rad = {0.0, 2e-3, 0.0};
  SimpleMountModel m(p);
  const JointAngles start{0.5, 0.6, 0.7};
  m.reset(start, 0);
  const double lsb = kTwoPi / 65536.0;
  for (int k = 1; k <= 20; ++k) {
    const MountReadings r = m.sync(k * kCycle);
    for (int leg = 0; leg < 3; ++leg) {
      const BetaSample& s = r.beta[leg];
      ASSERT_TRUE(s.valid);
      // Decoded at the centre of a count.
      EXPECT_NEAR(std::fmod(s.beta_rad / lsb, 1.0), 0.5, 1e-6);
      // Sampled on the encoder's phase, received 0.6 ms later, the newest one before the SYNC.
      const std::int64_t sample = s.receive_ns - p.beta_latency_ns;
      EXPECT_EQ((sample - p.beta_phase_ns[leg]) % p.beta_period_ns, 0);
      EXPECT_LE(s.receive_ns, r.sync_ns);
      EXPECT_GT(s.receive_ns, r.sync_ns - p.beta_period_ns);
    }
    // At rest: β = α_joint + β offset, within half a count; the drive reports α without the
    // drive-side offset.
    EXPECT_NEAR(r.beta[0].beta_rad, start[0] + 1e-3, 0.5 * lsb + 1e-12);
    EXPECT_NEAR(r.beta[1].beta_rad, start[1] + 2e-3, 0.5 * lsb + 1e-12);
    EXPECT_EQ(r.alpha_actual_rad, start);
  }
}

}  // namespace
}  // namespace zenith::ctl
