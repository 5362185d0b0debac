// The tracking mutants against the mutant twin: what the cases will see of them, at unit level.
#include <gtest/gtest.h>

#include "controller/mutation/mutant.hpp"
#include "controller/tracking/test/scenarios.hpp"

namespace zenith::ctl::tracking {
namespace {

static_assert(kMutantBuild, "this test runs against the mutant twin only");

using test::fixed;
using test::kHold;

// Where the conical scan's correction is after a minute, the beacon 0.1° off a fixed reference.
double conical_error_deg() {
  LoopParams p;
  p.tracking.mode = TrackingMode::kConicalScan;
  const Vec2 offset_rad(deg_to_rad(0.1), deg_to_rad(-0.05));
  TrackingLoop loop(p, fixed(kHold), fixed(offset_boresight(kHold, offset_rad)));
  loop.run_until(60 * kSecondNs);
  return rad_to_deg((loop.outputs().correction_rad - offset_rad).norm());
}

TEST(TrackingMutants, WrongDemodulationSignDiverges) {
  EXPECT_LT(conical_error_deg(), 0.01);
  ScopedMutant m(Mutant::kScanDemodSign);
  // Pushed away from the beacon until the fade guard stops it, some 3 dB down: far off the beam.
  EXPECT_GT(conical_error_deg(), 0.5);
}

// The loss after ten minutes of step track, the beacon fixed 0.1° off.
double step_track_loss_db() {
  LoopParams p;
  p.tracking.mode = TrackingMode::kStepTrack;
  TrackingLoop loop(p, fixed(kHold), fixed(offset_boresight(kHold, Vec2(deg_to_rad(0.1), 0.0))));
  loop.run_until(600 * kSecondNs);
  return loop.beam().loss_db(loop.boresight());
}

TEST(TrackingMutants, StepTrackThatNeverReversesLosesThePeak) {
  EXPECT_LT(step_track_loss_db(), 0.1);
  ScopedMutant m(Mutant::kStepNoReversal);
  EXPECT_GT(step_track_loss_db(), 10.0);
}

}  // namespace
}  // namespace zenith::ctl::tracking
