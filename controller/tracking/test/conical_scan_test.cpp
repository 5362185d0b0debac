// Conical scan: the demodulation's sign and size on both axes, and the closed loop on a pass
// with a heading error that the program track alone cannot remove.
#include <gtest/gtest.h>

#include "controller/tracking/test/scenarios.hpp"

namespace zenith::ctl::tracking {
namespace {

using test::fixed;
using test::kHold;

LoopParams conical_params(BeamPattern pattern = BeamPattern::kGaussian) {
  LoopParams p;
  p.tracking.mode = TrackingMode::kConicalScan;
  p.beam.pattern = pattern;
  p.beam.noise_db = 0.1;
  return p;
}

// The beacon's position as the scan measured it (the correction plus the estimate), averaged
// over the first ten periods, the beacon at `offset` from a fixed reference.
Vec2 measured_beacon(const Vec2& offset_rad, BeamPattern pattern) {
  TrackingLoop loop(conical_params(pattern), fixed(kHold),
                    fixed(offset_boresight(kHold, offset_rad)));
  Vec2 sum_rad = Vec2::Zero();
  std::uint32_t seen = 0;
  while (seen < 10) {
    loop.cycle();
    if (loop.outputs().estimates > seen) {
      ++seen;
      sum_rad += loop.outputs().correction_rad + loop.outputs().estimated_offset_rad;
    }
  }
  return sum_rad / 10.0;
}

class Demodulation : public ::testing::TestWithParam<Vec2> {};

TEST_P(Demodulation, RecoversTheOffsetsSignAndSize) {
  const Vec2 offset_rad = GetParam();
  const Vec2 estimate_rad = measured_beacon(offset_rad, BeamPattern::kGaussian);
  EXPECT_NEAR(estimate_rad.x(), offset_rad.x(), deg_to_rad(0.005));
  EXPECT_NEAR(estimate_rad.y(), offset_rad.y(), deg_to_rad(0.005));
  // The Airy lobe is a little flatter than the 12 (θ/θ3dB)² the gain assumes: smaller, same way.
  const Vec2 airy_rad = measured_beacon(offset_rad, BeamPattern::kAiry);
  EXPECT_GT(airy_rad.dot(offset_rad), 0.8 * offset_rad.squaredNorm());
  EXPECT_LT(airy_rad.norm(), 1.05 * offset_rad.norm());
}

INSTANTIATE_TEST_SUITE_P(BothAxes, Demodulation,
                         ::testing::Values(Vec2(deg_to_rad(0.1), 0.0), Vec2(deg_to_rad(-0.1), 0.0),
                                           Vec2(0.0, deg_to_rad(0.1)), Vec2(0.0, deg_to_rad(-0.15)),
                                           Vec2(deg_to_rad(-0.07), deg_to_rad(0.05))));

TEST(ConicalScan, RadiusKeepsTheMeanLossAtTheBound) {
  const TrackingConfig c;
  const double a = scan_radius_rad(c);
  EXPECT_NEAR(12.0 * (a / c.beamwidth_rad) * (a / c.beamwidth_rad), c.scan_loss_db, 1e-12);
  // Measured on the beam model: circling the beacon at a costs the bound.
  BeamModelParams beam;
  beam.pattern = BeamPattern::kGaussian;
  EXPECT_NEAR(-BeamModel(beam).gain_db(a), 0.2, 1e-9);
}

struct PassResult {
  double rms_rad;
  Vec2 estimate_rad;
};

PassResult fly_pass(TrackingMode mode, double offset_rad) {
  LoopParams p = conical_params(BeamPattern::kAiry);
  p.tracking.mode = mode;
  TrackingLoop loop(p, test::pass_reference, test::pass_beacon(offset_rad));
  const std::int64_t period_ns = std::llround(p.tracking.scan_period_s * 1e9);
  ScanCentreStats stats(period_ns, 60 * kSecondNs);
  loop.run_until(180 * kSecondNs, [&](const TrackingLoop& l) { stats.add(l); });
  EXPECT_GT(stats.periods(), 50u);
  return {stats.rms_rad(), loop.outputs().correction_rad};
}

TEST(ConicalScan, CorrectsAHeadingErrorOnAPass) {
  const double offset_rad = deg_to_rad(0.3);
  const PassResult program = fly_pass(TrackingMode::kProgram, offset_rad);
  EXPECT_NEAR(rad_to_deg(program.rms_rad), 0.3, 0.01);
  const PassResult conical = fly_pass(TrackingMode::kConicalScan, offset_rad);
  EXPECT_LT(rad_to_deg(conical.rms_rad), 0.02);
  EXPECT_NEAR(rad_to_deg(conical.estimate_rad.norm()), 0.3, 0.03);
}

TEST(ConicalScan, HoldsThroughAFadeInAPassAndRecovers) {
  LoopParams p = conical_params(BeamPattern::kAiry);
  TrackingLoop loop(p, test::pass_reference, test::pass_beacon(deg_to_rad(0.3)));
  const std::int64_t period_ns = std::llround(p.tracking.scan_period_s * 1e9);
  loop.run_until(90 * kSecondNs);
  // Ten seconds without lock: the correction held, the scan centre stays near the beacon.
  loop.beam().set_lock_lost(true);
  ScanCentreStats during(period_ns, loop.now_ns() + period_ns);
  bool held = false;
  loop.run_until(100 * kSecondNs, [&](const TrackingLoop& l) {
    during.add(l);
    held = held || l.outputs().state == TrackingState::kHolding;
  });
  loop.beam().set_lock_lost(false);
  ScanCentreStats after(period_ns, 110 * kSecondNs);
  loop.run_until(180 * kSecondNs, [&](const TrackingLoop& l) { after.add(l); });
  EXPECT_TRUE(held);
  EXPECT_LT(rad_to_deg(during.rms_rad()), 0.03);
  EXPECT_EQ(loop.outputs().state, TrackingState::kTracking);
  EXPECT_LT(rad_to_deg(after.rms_rad()), 0.02);
}

TEST(ConicalScan, HoldsWithoutSignalThenDecaysToProgramTrack) {
  const LoopParams p = conical_params();
  const Vec2 offset_rad(deg_to_rad(0.2), 0.0);
  TrackingLoop loop(p, fixed(kHold), fixed(offset_boresight(kHold, offset_rad)));
  loop.run_until(60 * kSecondNs);
  const Vec2 reached_rad = loop.outputs().correction_rad;
  EXPECT_NEAR(rad_to_deg((reached_rad - offset_rad).norm()), 0.0, 0.01);
  loop.beam().set_lock_lost(true);
  loop.run_until(60 * kSecondNs + 2 * std::llround(1e9 * p.tracking.scan_period_s));
  const Vec2 held_rad = loop.outputs().correction_rad;  // the last ramp is complete
  EXPECT_NEAR(rad_to_deg((held_rad - reached_rad).norm()), 0.0, 0.005);
  loop.run_until(60 * kSecondNs + std::llround(0.9e9 * p.tracking.scan_memory_time_s));
  EXPECT_EQ(loop.outputs().state, TrackingState::kHolding);
  EXPECT_EQ(loop.outputs().correction_rad, held_rad);
  loop.run_until(60 * kSecondNs + std::llround(1e9 * (p.tracking.scan_memory_time_s +
                                                      6.0 * p.tracking.correction_decay_s)));
  EXPECT_EQ(loop.outputs().state, TrackingState::kDecaying);
  EXPECT_LT(loop.outputs().correction_rad.norm(), 0.01 * reached_rad.norm());
}

}  // namespace
}  // namespace zenith::ctl::tracking
