// The track beacon: through its rows, held outside them, smooth and close to a constant-rate pass
// between rows (the ends too), and through zenith where the azimuth jumps.
#include "plant/rf/track_beacon.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "plant/kinematics/site_frame.hpp"

namespace zenith::plant::rf {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

std::int64_t ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

// A pass along a great circle at a constant rate: tilted 30° from the zenith plane, 0.3°/s.
Eigen::Vector3d pass_at(double t_s) {
  const double a = (t_s - 150.0) * 0.3 * kDeg;
  const Eigen::Vector3d top = site_direction(90.0, 60.0);
  const Eigen::Vector3d along = Eigen::Vector3d(0.0, 1.0, 0.0);
  return std::cos(a) * top + std::sin(a) * along;
}

std::vector<TrackPoint> rows_of_pass(double step_s) {
  std::vector<TrackPoint> rows;
  for (double t = 0.0; t <= 300.0 + 1e-9; t += step_s) {
    const SitePointing p = site_pointing(pass_at(t));
    rows.push_back({t, p.azimuth_deg, p.elevation_deg});
  }
  return rows;
}

TEST(TrackBeacon, PassesThroughItsRowsAndHoldsOutside) {
  const auto rows = rows_of_pass(10.0);
  const TrackBeacon track(rows);
  for (const TrackPoint& r : rows) {
    EXPECT_LT(angle_between(track.direction_site(ns(r.t_s)), site_direction(r.az_deg, r.el_deg)),
              1e-12);
  }
  EXPECT_EQ(track.direction_site(ns(-5.0)), track.direction_site(0));
  EXPECT_EQ(track.direction_site(ns(400.0)), track.direction_site(ns(300.0)));
  EXPECT_EQ(track.first_s(), 0.0);
  EXPECT_EQ(track.last_s(), 300.0);
}

TEST(TrackBeacon, FollowsAConstantRatePassBetweenRows) {
  // 10 s rows of a 0.3°/s pass (ω h = 0.052 rad). The run-out ends hold the curvature of the
  // second row, which errs by about (ω h)³ / 24 in the first and last intervals; inward the end
  // effect falls by about 2 − √3 per interval to the interior's (5/384)(ω h)⁴ (docs/plant-rf.md).
  const TrackBeacon track(rows_of_pass(10.0));
  const double wh = 0.3 * kDeg * 10.0;
  double worst = 0.0, worst_inside = 0.0;
  for (double t = 0.0; t <= 300.0; t += 0.25) {
    const double e = angle_between(track.direction_site(ns(t)), pass_at(t));
    worst = std::max(worst, e);
    if (t > 60.0 && t < 240.0) worst_inside = std::max(worst_inside, e);
  }
  EXPECT_LT(worst, std::pow(wh, 3) / 20);
  EXPECT_GT(worst, std::pow(wh, 3) / 30);  // the end effect is there: the bound is tight
  EXPECT_LT(worst_inside, 3 * 5.0 / 384 * std::pow(wh, 4));
  // The rate is continuous across a row (C¹ and more): equal one-sided rates at t = 100 s.
  const double h = 1e-3;
  const auto rate = [&](double t0, double t1) {
    return angle_between(track.direction_site(ns(t0)), track.direction_site(ns(t1))) / (t1 - t0);
  };
  EXPECT_NEAR(rate(100.0 - h, 100.0), rate(100.0, 100.0 + h), 1e-8);
  EXPECT_NEAR(rate(100.0, 100.0 + h), 0.3 * kDeg, 1e-6);
}

TEST(TrackBeacon, ThroughZenithTheAzimuthJumpIsNothing) {
  // North to south over the zenith at 1°/s: az 0 then 180, rows every 5 s.
  std::vector<TrackPoint> rows;
  for (int k = 0; k <= 12; ++k) {
    const double el = 60.0 + 5.0 * k;
    rows.push_back({5.0 * k, el <= 90.0 ? 0.0 : 180.0, el <= 90.0 ? el : 180.0 - el});
  }
  const TrackBeacon track(rows);
  const double wh = 1.0 * kDeg * 5.0;
  for (double t = 0.0; t <= 60.0; t += 0.5) {
    const double a = (60.0 + t) * kDeg;
    const Eigen::Vector3d truth(0.0, std::cos(a), std::sin(a));
    EXPECT_LT(angle_between(track.direction_site(ns(t)), truth), std::pow(wh, 3) / 20) << t;
  }
}

TEST(TrackBeacon, RefusesBadTables) {
  EXPECT_THROW(TrackBeacon({{0.0, 0.0, 10.0}}), std::invalid_argument);
  EXPECT_THROW(TrackBeacon({{0.0, 0.0, 10.0}, {0.0, 1.0, 10.0}}), std::invalid_argument);
  EXPECT_THROW(TrackBeacon({{0.0, 0.0, 10.0}, {1.0, NAN, 10.0}}), std::invalid_argument);
  // Two rows: the chord, renormalised.
  const TrackBeacon two({{0.0, 0.0, 10.0}, {10.0, 10.0, 10.0}});
  EXPECT_NEAR(site_pointing(two.direction_site(ns(5.0))).azimuth_deg, 5.0, 1e-9);
}

}  // namespace
}  // namespace zenith::plant::rf
