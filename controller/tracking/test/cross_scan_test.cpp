// Cross scan: the parabola's vertex on each axis finds the beacon.
#include <gtest/gtest.h>

#include "controller/tracking/test/scenarios.hpp"

namespace zenith::ctl::tracking {
namespace {

using test::fixed;
using test::kHold;

TEST(CrossScan, FindsThePeakOnBothAxes) {
  LoopParams p;
  p.tracking.mode = TrackingMode::kCrossScan;
  p.beam.noise_db = 0.1;
  const Vec2 offset_rad(deg_to_rad(0.25), deg_to_rad(-0.15));
  TrackingLoop loop(p, fixed(kHold), fixed(offset_boresight(kHold, offset_rad)));
  // The first sweep of each axis already measures its offset.
  loop.run_until(std::llround(2e9 * p.tracking.cross_axis_time_s) + kCycleNs);
  ASSERT_EQ(loop.outputs().estimates, 2u);
  EXPECT_NEAR(rad_to_deg(loop.outputs().estimated_offset_rad.x()), 0.25, 0.02);
  EXPECT_NEAR(rad_to_deg(loop.outputs().estimated_offset_rad.y()), -0.15, 0.02);
  // And the correction converges onto it.
  loop.run_until(120 * kSecondNs);
  EXPECT_EQ(loop.outputs().state, TrackingState::kTracking);
  EXPECT_LT(rad_to_deg((loop.outputs().correction_rad - offset_rad).norm()), 0.02);
}

TEST(CrossScan, SweepAmplitudeKeepsTheMeanLossAtTheBound) {
  const TrackingConfig c;
  const double w = sweep_amplitude_rad(c) / c.beamwidth_rad;
  EXPECT_NEAR(12.0 * w * w / 2.0, c.scan_loss_db, 1e-12);  // the mean of sin² is 1/2
}

}  // namespace
}  // namespace zenith::ctl::tracking
