// Program track and point-to references: continuity, feedforward against numerical derivatives,
// the pass over zenith, and the slew's limits.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "controller/control/overhead_pass.hpp"
#include "controller/control/program_track.hpp"
#include "controller/control/slew_profile.hpp"
#include "controller/control/trajectory.hpp"

namespace zenith::ctl {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;
constexpr std::int64_t kMs = 1'000'000;

ProgramTrack pass_track(double max_el_deg, std::int64_t step_ns = kSecond) {
  OverheadPass pass;
  pass.max_elevation_rad = deg_to_rad(max_el_deg);
  pass.culmination_ns = 0;
  const ProgramTrackCommand table = pass_table(pass, -60 * kSecond, 60 * kSecond, step_ns);
  std::vector<TrackKnot> knots;
  for (const TrackPoint& p : table.points) {
    knots.push_back({p.t_ns, mount_boresight_from_site({}, p.site)});
  }
  return ProgramTrack(std::move(knots));
}

// Tᵀ db/dt and Tᵀ d²b/dt² by central differences.
void numerical_derivatives(const auto& reference, std::int64_t t, Vec2& velocity, Vec2& accel) {
  const std::int64_t h_ns = kMs;
  const double h = 1e-3;
  const Vec3 b = reference.evaluate(t).boresight;
  const Vec3 before = reference.evaluate(t - h_ns).boresight;
  const Vec3 after = reference.evaluate(t + h_ns).boresight;
  const auto basis = tangent_basis(b);
  velocity = basis.transpose() * (after - before) / (2.0 * h);
  accel = basis.transpose() * (after - 2.0 * b + before) / (h * h);
}

TEST(ProgramTrack, PassesThroughItsKnotsAndClampsOutside) {
  const ProgramTrack track = pass_track(60.0);
  for (const TrackKnot& k : track.knots()) {
    EXPECT_NEAR((track.evaluate(k.t_ns).boresight - k.boresight).norm(), 0.0, 1e-15);
  }
  const ReferenceSample before = track.evaluate(track.start_ns() - 5 * kSecond);
  EXPECT_EQ(before.boresight, track.knots().front().boresight);
  EXPECT_EQ(before.velocity_rad_s, Vec2::Zero());
  const ReferenceSample after = track.evaluate(track.end_ns() + 5 * kSecond);
  EXPECT_EQ(after.boresight, track.knots().back().boresight);
  EXPECT_EQ(after.accel_rad_s2, Vec2::Zero());
}

TEST(ProgramTrack, RejectsBadTables) {
  EXPECT_THROW(ProgramTrack({{0, Vec3::UnitZ()}}), std::invalid_argument);
  EXPECT_THROW(ProgramTrack({{0, Vec3::UnitZ()}, {0, Vec3::UnitZ()}}), std::invalid_argument);
  EXPECT_THROW(ProgramTrack({{0, Vec3::UnitZ()}, {1, Vec3(1, 1, 1)}}), std::invalid_argument);
}

TEST(ProgramTrack, FeedforwardIsTheDerivativeOfThePosition) {
  for (double max_el : {45.0, 89.9, 90.0}) {
    const ProgramTrack track = pass_track(max_el);
    for (std::int64_t t = track.start_ns() + 300 * kMs; t < track.end_ns() - kSecond;
         t += 1700 * kMs) {
      const ReferenceSample r = track.evaluate(t);
      Vec2 v, a;
      numerical_derivatives(track, t, v, a);
      EXPECT_NEAR((r.velocity_rad_s - v).norm(), 0.0, 1e-8) << "max el " << max_el << " t " << t;
      EXPECT_NEAR((r.accel_rad_s2 - a).norm(), 0.0, 2e-5) << "max el " << max_el << " t " << t;
    }
  }
}

// C¹ at the knots: the cubic Hermite pieces share position and velocity there.
TEST(ProgramTrack, ContinuousAcrossKnots) {
  const ProgramTrack track = pass_track(80.0);
  const auto& knots = track.knots();
  for (std::size_t i = 1; i + 1 < knots.size(); ++i) {
    const ReferenceSample left = track.evaluate(knots[i].t_ns - 1);
    const ReferenceSample right = track.evaluate(knots[i].t_ns + 1);
    EXPECT_LT(great_circle_rad(left.boresight, right.boresight), 1e-10);
    EXPECT_LT((left.velocity_rad_s - right.velocity_rad_s).norm(), 1e-8);
  }
}

// Over exactly zenith (az jumps by 180° there) the reference moves at the pass's rate, no faster,
// and its velocity stays continuous; interpolation error against the true pass is tiny.
TEST(ProgramTrack, ThroughZenithWithoutAJump) {
  for (double max_el : {89.9, 90.0}) {
    OverheadPass pass;
    pass.max_elevation_rad = deg_to_rad(max_el);
    pass.culmination_ns = 0;
    const ProgramTrack track = pass_track(max_el);
    const double peak = pass_peak_rate_rad_s(pass);
    Vec3 last = track.evaluate(-10 * kSecond).boresight;
    Vec2 last_velocity = track.evaluate(-10 * kSecond).velocity_rad_s;
    double max_el_seen = 0.0, max_interpolation_error = 0.0;
    for (std::int64_t t = -10 * kSecond + 10 * kMs; t <= 10 * kSecond; t += 10 * kMs) {
      const ReferenceSample r = track.evaluate(t);
      EXPECT_LE(great_circle_rad(last, r.boresight), peak * 0.01 * 1.001) << t;
      // Velocity in the (continuous) transported basis changes by at most accel·dt.
      EXPECT_LT((r.velocity_rad_s - last_velocity).norm(), 1e-4) << t;
      max_el_seen = std::max(max_el_seen, pointing_from_boresight(r.boresight).el_rad);
      const Vec3 truth = mount_boresight_from_site({}, pass_direction(pass, t));
      max_interpolation_error =
          std::max(max_interpolation_error, great_circle_rad(truth, r.boresight));
      last = r.boresight;
      last_velocity = r.velocity_rad_s;
    }
    EXPECT_NEAR(rad_to_deg(max_el_seen), max_el, 1e-3);
    EXPECT_LT(rad_to_deg(max_interpolation_error), 1e-4) << "max el " << max_el;
  }
}

TEST(TrapezoidalProfile, RespectsLimitsAndArrives) {
  const TrajectoryLimits limits{deg_to_rad(5.0), deg_to_rad(4.0)};
  for (double distance_deg : {0.0, 0.3, 6.25, 40.0}) {
    const TrapezoidalProfile p(deg_to_rad(distance_deg), limits);
    const double d = deg_to_rad(distance_deg);
    // Triangle below v²/a, trapezoid above.
    const double expected =
        d < 0.0 ? 0.0
        : d >= limits.max_rate_rad_s * limits.max_rate_rad_s / limits.max_accel_rad_s2
            ? d / limits.max_rate_rad_s + limits.max_rate_rad_s / limits.max_accel_rad_s2
            : 2.0 * std::sqrt(d / limits.max_accel_rad_s2);
    EXPECT_NEAR(p.duration_s(), expected, 1e-12) << distance_deg;
    double last_position = 0.0, last_rate = 0.0;
    const double dt = 1e-3;
    for (double t = dt; t < p.duration_s() + 0.1; t += dt) {
      const auto s = p.at(t);
      EXPECT_LE(s.rate_rad_s, limits.max_rate_rad_s * (1 + 1e-12));
      EXPECT_LE(std::abs(s.accel_rad_s2), limits.max_accel_rad_s2 * (1 + 1e-12));
      // The trapezoid rule, exact but where a corner of the profile falls inside the step.
      EXPECT_NEAR((s.position_rad - last_position) / dt, 0.5 * (s.rate_rad_s + last_rate),
                  0.25 * limits.max_accel_rad_s2 * dt);
      last_position = s.position_rad;
      last_rate = s.rate_rad_s;
    }
    EXPECT_NEAR(p.at(p.duration_s()).position_rad, d, 1e-12);
    EXPECT_EQ(p.at(p.duration_s() + 1.0).rate_rad_s, 0.0);
  }
}

TEST(GreatCircleSlew, StaysOnTheGreatCircleWithMatchingFeedforward) {
  const Vec3 from = boresight_from_pointing({deg_to_rad(20.0), deg_to_rad(30.0)});
  const Vec3 to = boresight_from_pointing({deg_to_rad(200.0), deg_to_rad(60.0)});  // over zenith
  const TrajectoryLimits limits{deg_to_rad(5.0), deg_to_rad(5.0)};
  const GreatCircleSlew slew(from, to, limits, 3 * kSecond);
  const Vec3 axis = from.cross(to).normalized();
  EXPECT_NEAR(slew.angle_rad(), great_circle_rad(from, to), 1e-15);
  EXPECT_EQ(slew.evaluate(kSecond).boresight, from);
  EXPECT_EQ(slew.evaluate(slew.end_ns()).boresight, to);
  for (std::int64_t t = 3 * kSecond + 7 * kMs; t < slew.end_ns() - 2 * kMs; t += 97 * kMs) {
    const ReferenceSample r = slew.evaluate(t);
    EXPECT_NEAR(r.boresight.dot(axis), 0.0, 1e-14);
    EXPECT_LE(r.velocity_rad_s.norm(), limits.max_rate_rad_s * (1 + 1e-12));
    Vec2 v, a;
    numerical_derivatives(slew, t, v, a);
    EXPECT_NEAR((r.velocity_rad_s - v).norm(), 0.0, 1e-8) << t;
    // The second difference is off only within a step of the profile's corners.
    const std::int64_t ramp_ns = 1 * kSecond;  // v/a
    const std::int64_t corners[] = {3 * kSecond + ramp_ns, slew.end_ns() - ramp_ns};
    if (std::abs(t - corners[0]) > 2 * kMs && std::abs(t - corners[1]) > 2 * kMs) {
      EXPECT_NEAR((r.accel_rad_s2 - a).norm(), 0.0, 1e-5) << t;
    }
  }
}

TEST(Trajectory, AcquisitionMeetsTheTrackWithoutAPositionJump) {
  const ProgramTrack track = pass_track(70.0);
  const Vec3 from = boresight_from_pointing({deg_to_rad(300.0), deg_to_rad(40.0)});
  const TrajectoryLimits limits{deg_to_rad(5.0), deg_to_rad(5.0)};
  const std::int64_t now = track.start_ns() + 20 * kSecond;  // the track is already moving
  const Trajectory t = Trajectory::program_track(track, from, limits, now);
  EXPECT_EQ(t.kind(), TrajectoryKind::kProgramTrack);
  EXPECT_NEAR((t.evaluate(now).boresight - from).norm(), 0.0, 1e-15);
  Vec3 last = from;
  double max_step = 0.0;
  for (std::int64_t s = now + 10 * kMs; s < now + 60 * kSecond; s += 10 * kMs) {
    const Vec3 b = t.evaluate(s).boresight;
    max_step = std::max(max_step, great_circle_rad(last, b));
    last = b;
  }
  // Never faster than the slew's rate limit: no jump where the acquisition hands over.
  EXPECT_LE(max_step, limits.max_rate_rad_s * 0.01 * 1.001);
  EXPECT_NEAR(
      (t.evaluate(now + 60 * kSecond).boresight - track.evaluate(now + 60 * kSecond).boresight)
          .norm(),
      0.0, 1e-15);
}

TEST(Trajectory, KindsAndFinish) {
  const Vec3 a = boresight_from_pointing({0.1, 0.5}), b = boresight_from_pointing({0.3, 0.7});
  const TrajectoryLimits limits{0.1, 0.1};
  EXPECT_EQ(Trajectory::hold(a).kind(), TrajectoryKind::kHold);
  EXPECT_TRUE(Trajectory::hold(a).finished(0));
  const Trajectory stow = Trajectory::stow(a, b, limits, 0);
  EXPECT_EQ(stow.kind(), TrajectoryKind::kStow);
  EXPECT_FALSE(stow.finished(kSecond));
  EXPECT_TRUE(stow.finished(100 * kSecond));
  EXPECT_EQ(to_string(TrajectoryKind::kProgramTrack), "program track");
}

}  // namespace
}  // namespace zenith::ctl
