// The pieces of the loop on their own: joint limiter, tangent-plane PI, β age compensation.
#include <gtest/gtest.h>

#include <cmath>

#include "controller/control/beta_samples.hpp"
#include "controller/control/joint_target_limiter.hpp"
#include "controller/control/tangent_pi.hpp"

namespace zenith::ctl {
namespace {

constexpr double kT = 0.01;

TEST(JointTargetLimiter, InsideTheLimitsTheTargetIsExact) {
  JointLimits limits;
  JointTargetLimiter limiter(limits, kT);
  const JointAngles start{0.5, 0.6, 0.7};
  // A smooth motion well inside rate and acceleration limits, started on its own path.
  auto path = [&](int k, JointAngles& position, JointAngles& velocity) {
    const double t = k * kT, w = 2.0;
    for (int j = 0; j < 3; ++j) {
      position[j] = start[j] + 0.01 * std::sin(w * t + j);
      velocity[j] = 0.01 * w * std::cos(w * t + j);
    }
  };
  JointAngles p0, v0;
  path(0, p0, v0);
  limiter.reset(p0, v0);
  for (int k = 1; k < 200; ++k) {
    JointAngles wanted, velocity;
    path(k, wanted, velocity);
    JointAngles target;
    const JointLimiterFlags f = limiter.apply(wanted, velocity, target);
    EXPECT_FALSE(f.rate_limited || f.accel_limited || f.position_limited) << k;
    EXPECT_EQ(target, wanted) << k;  // bit for bit
  }
}

TEST(JointTargetLimiter, LargeStepIsTimeOptimalWithoutOvershoot) {
  JointLimits limits;
  limits.max_rate_rad_s = 0.2;
  limits.max_accel_rad_s2 = 0.5;
  JointTargetLimiter limiter(limits, kT);
  limiter.reset({0.5, 0.5, 0.5});
  const JointAngles wanted{0.8, 0.5, 0.45};  // +0.3 (reaches the rate), 0, −0.05 (does not)
  JointAngles target{}, last{0.5, 0.5, 0.5}, last_velocity{};
  bool rate_seen = false;
  int arrived_at = -1;
  for (int k = 0; k < 400; ++k) {
    const JointLimiterFlags f = limiter.apply(wanted, {}, target);
    rate_seen |= f.rate_limited;
    for (int j = 0; j < 3; ++j) {
      const double v = (target[j] - last[j]) / kT;
      EXPECT_LE(std::abs(v), limits.max_rate_rad_s * (1 + 1e-12));
      EXPECT_LE(std::abs(v - last_velocity[j]), limits.max_accel_rad_s2 * kT * (1 + 1e-9));
      last_velocity[j] = v;
    }
    // No overshoot beyond the last cycle's rounding of the braking curve, aT²/2.
    const double slack = 0.5 * limits.max_accel_rad_s2 * kT * kT;
    EXPECT_LE(target[0], wanted[0] + slack) << "overshoot at " << k;
    EXPECT_GE(target[2], wanted[2] - slack) << "overshoot at " << k;
    EXPECT_EQ(target[1], 0.5);
    if (arrived_at < 0 && target == wanted) arrived_at = k;
    last = target;
  }
  EXPECT_TRUE(rate_seen);
  // Time-optimal for 0.3 rad at 0.2 rad/s, 0.5 rad/s²: 0.3/0.2 + 0.2/0.5 = 1.9 s; within a few
  // cycles of discretisation.
  EXPECT_GE(arrived_at, 188);
  EXPECT_LE(arrived_at, 200);
}

TEST(JointTargetLimiter, ClampsToTheJointLimits) {
  JointLimits limits;
  limits.min_rad = 0.2;
  limits.max_rad = 0.9;
  JointTargetLimiter limiter(limits, kT);
  limiter.reset({0.25, 0.5, 0.85});
  JointAngles target{};
  bool flagged = false;
  for (int k = 0; k < 300; ++k) {
    flagged |= limiter.apply({0.1, 0.5, 1.2}, {}, target).position_limited;
    EXPECT_GE(target[0], limits.min_rad);
    EXPECT_LE(target[2], limits.max_rad);
  }
  EXPECT_TRUE(flagged);
  EXPECT_NEAR(target[0], 0.2, 1e-12);
  EXPECT_NEAR(target[2], 0.9, 1e-12);
}

TEST(TangentPi, DeadZoneClampAndBumplessStart) {
  LoopGains g;
  g.kp = 0.2;
  g.ki_1_s = 10.0;
  g.integrator_limit_rad = 1e-3;
  TangentPi pi(g);
  // Inside the dead zone nothing is integrated; the proportional term still acts.
  TangentPi::Update u = pi.update(Vec2(5e-5, 0.0), kT, 1e-4, 0.0);
  EXPECT_EQ(u.integrator_rad, Vec2::Zero());
  EXPECT_NEAR(u.correction_rad.x(), -1e-5, 1e-18);
  // Outside, the excess is integrated, against the error's sign.
  u = pi.update(Vec2(0.0, 3e-4), kT, 1e-4, 0.0);
  EXPECT_NEAR(u.integrator_rad.y(), -10.0 * kT * 2e-4, 1e-15);
  pi.commit(u, true);
  EXPECT_EQ(pi.integrator_rad(), u.integrator_rad);
  // The clamp holds the norm.
  for (int k = 0; k < 1000; ++k) {
    u = pi.update(Vec2(1e-2, 1e-2), kT, 0.0, 0.0);
    pi.commit(u, true);
  }
  EXPECT_TRUE(u.clamped);
  EXPECT_NEAR(pi.integrator_rad().norm(), g.integrator_limit_rad, 1e-15);
  // Not committed, nothing changes.
  const Vec2 before = pi.integrator_rad();
  pi.commit(pi.update(Vec2(-1e-2, 0.0), kT, 0.0, 0.0), false);
  EXPECT_EQ(pi.integrator_rad(), before);
  // Bumpless: the first correction after initialise is the one handed over, up to one step of
  // integration.
  pi.initialise(Vec2(2e-4, -1e-4), Vec2(3e-4, 3e-4));
  u = pi.update(Vec2(3e-4, 3e-4), kT, 0.0, 0.0);
  EXPECT_LT((u.correction_rad - Vec2(2e-4, -1e-4)).norm(), g.ki_1_s * kT * 4.3e-4);
}

TEST(BetaSamples, CarriedForwardToTheSync) {
  const std::int64_t sync = 1'000'000'000;
  BetaSamples s{};
  s[0] = {0.50, sync - 1'000'000, true};  // received 1 ms before the SYNC
  s[1] = {0.60, sync - 9'400'000, true};
  s[2] = {0.70, sync + 100'000, true};  // "after" the SYNC: clock trouble, age 0.5 ms
  const JointAngles rate{0.1, -0.2, 0.3};
  const CompensatedBeta c = compensate_beta_age(s, rate, sync, 600'000, 30'000'000);
  EXPECT_TRUE(c.valid);
  EXPECT_NEAR(c.beta_rad[0], 0.50 + 0.1 * 1.6e-3, 1e-15);
  EXPECT_NEAR(c.beta_rad[1], 0.60 - 0.2 * 10.0e-3, 1e-15);
  EXPECT_NEAR(c.beta_rad[2], 0.70 + 0.3 * 0.5e-3, 1e-15);
  EXPECT_EQ(c.oldest_age_ns, 10'000'000);
  s[1].receive_ns = sync - 40'000'000;  // stale
  EXPECT_FALSE(compensate_beta_age(s, rate, sync, 600'000, 30'000'000).valid);
  s[1].receive_ns = sync - 1'000'000;
  s[2].valid = false;
  EXPECT_FALSE(compensate_beta_age(s, rate, sync, 600'000, 30'000'000).valid);
}

}  // namespace
}  // namespace zenith::ctl
