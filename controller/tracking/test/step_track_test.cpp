// Step track on a geostationary satellite (the reference a fixed hold): acquiring and following
// its figure-of-eight, the memory track through a 10-minute loss of lock, and the sidelobe
// guard's search from a start on a sidelobe. A 0.2° beam (an 8.4 m dish at 12 GHz) makes the
// ±0.1° figure-of-eight cost dB to a mount that does not follow it.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "controller/tracking/test/scenarios.hpp"

namespace zenith::ctl::tracking {
namespace {

using test::fixed;
using test::kHold;

constexpr double kBeamwidthRad = deg_to_rad(0.2);
// A day compressed 8 times (3 h), so that a 10-minute fade sees 8 times the real motion.
constexpr double kDayS = 3.0 * 3600.0;

LoopParams step_params() {
  LoopParams p;
  p.tracking.mode = TrackingMode::kStepTrack;
  p.tracking.beamwidth_rad = p.beam.beamwidth_rad = kBeamwidthRad;
  // The memory's line over a 45th of the (compressed) day, as 30 minutes are of a real one.
  p.tracking.memory_window_s = 240.0;
  p.beam.noise_db = 0.05;
  return p;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

struct DayResult {
  double p99_loss_db = 0.0;       ///< after the first minute, sampled every second
  double fade_max_loss_db = 0.0;  ///< during the loss of lock
  bool held = false;              ///< the memory track ran during it
};

// The day, starting 0.2° off the satellite's mean position, with the receiver out of lock for
// 10 minutes around half the period (where the satellite moves fastest).
DayResult step_track_day(const LoopParams& p) {
  const Vec3 satellite = offset_boresight(kHold, Vec2(deg_to_rad(0.2), 0.0));
  TrackingLoop loop(p, fixed(kHold), test::figure_of_eight(satellite, deg_to_rad(0.1), kDayS));
  const std::int64_t fade_from_ns = std::llround((kDayS / 2.0 - 300.0) * 1e9);
  const std::int64_t fade_to_ns = fade_from_ns + 600 * kSecondNs;
  std::vector<double> losses;
  DayResult r;
  while (loop.now_ns() < std::llround(kDayS * 1e9)) {
    const bool fade = loop.now_ns() >= fade_from_ns && loop.now_ns() < fade_to_ns;
    loop.beam().set_lock_lost(fade);
    loop.cycle();
    const double loss_db = loop.beam().loss_db(loop.boresight());
    if (loop.now_ns() > 60 * kSecondNs && loop.now_ns() % kSecondNs == 0) {
      losses.push_back(loss_db);
    }
    if (fade) {
      r.fade_max_loss_db = std::max(r.fade_max_loss_db, loss_db);
      r.held = r.held || loop.outputs().state == TrackingState::kHolding;
    }
  }
  r.p99_loss_db = percentile(losses, 0.99);
  return r;
}

TEST(StepTrack, FollowsAFigureOfEightAndItsMemoryThroughAFade) {
  const DayResult r = step_track_day(step_params());
  EXPECT_LT(r.p99_loss_db, 0.3);
  EXPECT_TRUE(r.held);
  EXPECT_LT(r.fade_max_loss_db, 0.3);
}

TEST(StepTrack, WithoutItsMemoryTheFadeCostsMore) {
  LoopParams p = step_params();
  p.tracking.step_memory_time_s = 2.0;  // the line is followed for 2 s, then held
  const DayResult r = step_track_day(p);
  EXPECT_GT(r.fade_max_loss_db, 0.5);
}

TEST(StepTrack, ProgramTrackAloneLosesTheFigureOfEight) {
  LoopParams p = step_params();
  p.tracking.mode = TrackingMode::kProgram;
  EXPECT_GT(step_track_day(p).p99_loss_db, 3.0);
}

// From the first sidelobe's peak (1.59 θ3dB off, −17.6 dB): the level is flat across the ring.
double loss_after_sidelobe_start(double guard_db) {
  LoopParams p = step_params();
  p.tracking.sidelobe_guard_db = guard_db;
  p.tracking.expected_peak_dbm = p.beam.peak_dbm;
  const Vec3 beacon = offset_boresight(kHold, Vec2(0.0, 1.589 * kBeamwidthRad));
  TrackingLoop loop(p, fixed(kHold), fixed(beacon));
  bool searched = false;
  loop.run_until(300 * kSecondNs, [&](const TrackingLoop& l) {
    searched = searched || l.outputs().state == TrackingState::kSearching;
  });
  EXPECT_EQ(searched, guard_db > 0.0);
  return loop.beam().loss_db(loop.boresight());
}

TEST(StepTrack, SidelobeGuardLeavesASidelobeStart) {
  EXPECT_GT(loss_after_sidelobe_start(0.0), 10.0);  // climbing alone stays on the ring
  EXPECT_LT(loss_after_sidelobe_start(10.0), 0.3);
}

TEST(StepTrack, StepIsAFractionOfTheBeamwidth) {
  TrackingConfig c;
  c.beamwidth_rad = kBeamwidthRad;
  EXPECT_DOUBLE_EQ(step_size_rad(c), 0.05 * kBeamwidthRad);
}

}  // namespace
}  // namespace zenith::ctl::tracking
