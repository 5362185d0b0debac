// The tracker's seam: configuration, modes, program track's zero offset, the measurement's
// pairing with the boresight at its time, and no allocation in step().
#include <gtest/gtest.h>

#include <stdexcept>

#include "controller/tracking/test/scenarios.hpp"
#include "controller/tracking/tracking_params.hpp"
#include "tools/testing/allocation_counter.hpp"

namespace zenith::ctl::tracking {
namespace {

using test::fixed;
using test::kHold;

TEST(TrackingConfig, DefaultsAreValidAndProgramTrack) {
  const TrackingConfig c;
  EXPECT_EQ(validate(c), "");
  EXPECT_EQ(c.mode, TrackingMode::kProgram);
}

TEST(TrackingConfig, RangesNameTheKey) {
  TrackingConfig c;
  c.beamwidth_rad = 0.0;
  EXPECT_NE(validate(c).find("tracking.beamwidth_deg"), std::string::npos) << validate(c);
  EXPECT_THROW(Tracker{c}, std::invalid_argument);
  c = TrackingConfig{};
  c.receiver_latency_ns = 2'000'000'000;
  EXPECT_NE(validate(c).find("tracking.receiver_latency_ms"), std::string::npos);
  c = TrackingConfig{};
  c.step_memory_time_s = 1.0;
  EXPECT_NE(validate(c).find("step_memory_time_s"), std::string::npos);
}

TEST(TrackingConfig, ModeNamesRoundTrip) {
  for (TrackingMode m : {TrackingMode::kProgram, TrackingMode::kConicalScan,
                         TrackingMode::kCrossScan, TrackingMode::kStepTrack}) {
    EXPECT_EQ(parse_tracking_mode(to_string(m)), m);
  }
  EXPECT_EQ(parse_tracking_mode("monopulse"), std::nullopt);
}

TEST(TrackingConfig, DocRowsCoverEveryKey) {
  const auto rows = params::tracking_rows(TrackingConfig{});
  ASSERT_EQ(rows.size(), params::tracking_params().size());
  EXPECT_EQ(rows.front().key, "beamwidth_deg");
  EXPECT_EQ(rows.front().default_text, "1.458");
}

TEST(Tracker, ProgramTrackAddsNothing) {
  LoopParams p;
  TrackingLoop loop(p, fixed(kHold), fixed(offset_boresight(kHold, Vec2(0.005, 0.0))));
  loop.run_until(10 * kSecondNs);
  EXPECT_EQ(loop.outputs().offset_rad, Vec2::Zero());
  EXPECT_EQ(loop.outputs().state, TrackingState::kProgram);
  EXPECT_TRUE(loop.outputs().locked);
}

TEST(Tracker, ModeSwitchHandsTheCorrectionOverAndProgramDropsIt) {
  LoopParams p;
  p.tracking.mode = TrackingMode::kConicalScan;
  const Vec2 offset_rad(deg_to_rad(0.2), deg_to_rad(0.1));
  TrackingLoop loop(p, fixed(kHold), fixed(offset_boresight(kHold, offset_rad)));
  loop.run_until(60 * kSecondNs);
  const Vec2 reached = loop.outputs().correction_rad;
  loop.tracker().set_mode(TrackingMode::kStepTrack, loop.now_ns());
  loop.cycle();
  EXPECT_EQ(loop.outputs().mode, TrackingMode::kStepTrack);
  EXPECT_NEAR((loop.outputs().correction_rad - reached).norm(), 0.0, 1e-12);
  loop.tracker().set_mode(TrackingMode::kProgram, loop.now_ns());
  loop.cycle();
  EXPECT_EQ(loop.outputs().offset_rad, Vec2::Zero());
}

TEST(Tracker, LatencyMismatchBiasesTheConicalEstimate) {
  // The level must be paired with the boresight of its own instant: a configured latency 60 ms
  // short of the receiver's rotates the estimate by the scan's angle in that time.
  const auto estimate = [](std::int64_t configured_latency_ns) {
    LoopParams p;
    p.tracking.mode = TrackingMode::kConicalScan;
    p.tracking.receiver_latency_ns = configured_latency_ns;
    p.beam.pattern = BeamPattern::kGaussian;
    p.beam.noise_db = 0.0;
    p.beam.latency_ns = 80'000'000;
    TrackingLoop loop(p, fixed(kHold), fixed(offset_boresight(kHold, Vec2(0.002, 0.0))));
    while (loop.outputs().estimates == 0) loop.cycle();
    return loop.outputs().estimated_offset_rad;
  };
  EXPECT_NEAR(estimate(80'000'000).y(), 0.0, 1e-5);
  EXPECT_GT(std::abs(estimate(20'000'000).y()), 1e-4);
}

TEST(Tracker, StepNeverAllocatesInAnyMode) {
  for (TrackingMode m : {TrackingMode::kProgram, TrackingMode::kConicalScan,
                         TrackingMode::kCrossScan, TrackingMode::kStepTrack}) {
    LoopParams p;
    p.tracking.mode = m;
    TrackingLoop loop(p, fixed(kHold), fixed(offset_boresight(kHold, Vec2(0.003, 0.001))));
    loop.run_until(2 * kSecondNs);
    Tracker& tracker = loop.tracker();
    TrackerInputs in = loop.inputs();
    TrackerOutputs out;
    const long before = testing::allocation_count();
    for (int i = 0; i < 3000; ++i) {
      in.sync_ns += kCycleNs;
      in.receiver.received_ns = in.sync_ns;
      in.receiver.level_dbm += (i % 7 == 0) ? 0.01 : -0.001;
      tracker.step(in, out);
    }
    EXPECT_EQ(testing::allocation_count(), before) << to_string(m);
  }
}

}  // namespace
}  // namespace zenith::ctl::tracking
