// CSP interpolation: one-period delay, velocity feed-forward, the first target after a reset,
// late targets, irregular SYNC, queued future targets.
#include "plant/physics/csp_interpolator.hpp"

#include <gtest/gtest.h>

namespace zenith::plant {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(CspInterpolator, RampsFromThePreviousTargetOverOnePeriodStartingAtTheSync) {
  CspInterpolator csp(10 * kMs);
  csp.reset(0.0, 0);
  csp.push(1.0, 10 * kMs);
  csp.push(2.0, 20 * kMs);
  EXPECT_DOUBLE_EQ(csp.at(5 * kMs).position_rad, 0.0);   // nothing latched yet
  EXPECT_DOUBLE_EQ(csp.at(10 * kMs).position_rad, 0.0);  // latched 1.0: the ramp starts
  EXPECT_DOUBLE_EQ(csp.at(15 * kMs).position_rad, 0.5);
  EXPECT_DOUBLE_EQ(csp.at(15 * kMs).velocity_rad_s, 100.0);  // 1 rad per 10 ms
  EXPECT_DOUBLE_EQ(csp.at(20 * kMs).position_rad, 1.0);  // reached one period later; 2.0 latched
  EXPECT_DOUBLE_EQ(csp.at(25 * kMs).position_rad, 1.5);
  EXPECT_DOUBLE_EQ(csp.latched_target_rad(), 2.0);
}

TEST(CspInterpolator, HoldsTheLastTargetWhenTheNextIsLate) {
  CspInterpolator csp(10 * kMs);
  csp.reset(0.0, 0);
  csp.push(1.0, 10 * kMs);
  EXPECT_DOUBLE_EQ(csp.at(20 * kMs).position_rad, 1.0);
  const PositionSetpoint late = csp.at(35 * kMs);
  EXPECT_DOUBLE_EQ(late.position_rad, 1.0);
  EXPECT_DOUBLE_EQ(late.velocity_rad_s, 0.0);
}

TEST(CspInterpolator, UsesTheMeasuredSyncPeriodAndFallsBackToTheNominalOne) {
  CspInterpolator csp(10 * kMs);
  csp.reset(0.0, 0);
  csp.push(0.0, 8 * kMs);
  csp.push(1.0, 16 * kMs);  // 8 ms period
  csp.at(16 * kMs);
  EXPECT_DOUBLE_EQ(csp.at(20 * kMs).position_rad, 0.5);
  // A gap of 50 ms (5 periods) is not a SYNC period: nominal 10 ms is used.
  csp.push(2.0, 66 * kMs);
  csp.at(66 * kMs);
  EXPECT_DOUBLE_EQ(csp.at(71 * kMs).position_rad, 1.5);
}

TEST(CspInterpolator, AnEarlySyncContinuesFromTheCurrentDemandWithoutAJump) {
  CspInterpolator csp(10 * kMs);
  csp.reset(0.0, 0);
  csp.push(0.0, 10 * kMs);
  csp.push(1.0, 20 * kMs);
  csp.push(2.0, 25 * kMs);  // jittered SYNC: the ramp to 1.0 is half done
  const double before = csp.at(25 * kMs - 1).position_rad;
  const double after = csp.at(25 * kMs).position_rad;
  EXPECT_NEAR(after, before, 1e-6);
  EXPECT_DOUBLE_EQ(after, 0.5);
}

TEST(CspInterpolator, ResetHoldsAndForgetsQueuedTargets) {
  CspInterpolator csp(10 * kMs);
  csp.reset(0.0, 0);
  csp.push(5.0, 10 * kMs);
  csp.reset(0.25, 5 * kMs);
  EXPECT_DOUBLE_EQ(csp.at(30 * kMs).position_rad, 0.25);
  EXPECT_DOUBLE_EQ(csp.at(30 * kMs).velocity_rad_s, 0.0);
}

TEST(CspInterpolator, RejectsANonPositivePeriod) {
  EXPECT_THROW(CspInterpolator(0), std::invalid_argument);
}

}  // namespace
}  // namespace zenith::plant
