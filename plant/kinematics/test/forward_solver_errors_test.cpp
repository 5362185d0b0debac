// The forward solver on mounts with assembly errors: how each error moves the platform.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "plant/kinematics/forward_solver.hpp"
#include "plant/kinematics/test/forward_solver_test_support.hpp"

namespace zenith::plant {
namespace {

using test::Design;
using test::expect_same_pose;
using test::ideal;
using test::kDefault;
using test::kDeg;
using test::make_solver;
using test::max_beta_minus_alpha;
using test::rotation_angle;

TEST(PlantForwardSolver, GeometryErrorsMoveThePlatformAsExpected) {
  ForwardSolver nominal_solver(MechanismGeometry::nominal());
  const double a = nominal_solver.home_joint_angle_rad();
  const JointAngles home{a, a, a};
  const ForwardResult base = nominal_solver.solve(home);
  ASSERT_EQ(base.status, SolveStatus::ok);
  const double dl = 1e-5;

  {  // All six links longer by dl: still a mirror, C rises by exactly 2 dl sin(alpha).
    GeometryErrors e;
    for (auto& leg : e.legs) leg.lower_link_error_m = leg.upper_link_error_m = dl;
    ForwardSolver s(MechanismGeometry::with_errors(e));
    const ForwardResult r = s.solve(home);
    ASSERT_EQ(r.status, SolveStatus::ok);
    EXPECT_NEAR(r.pose.position_m.z() - base.pose.position_m.z(), 2 * dl * std::sin(a), 1e-15);
    EXPECT_LE(rotation_angle(r.pose.rotation, Eigen::Matrix3d::Identity()), 1e-13);
    EXPECT_LE(max_beta_minus_alpha(r, home), 1e-12);
  }
  {  // Lower links only: the level platform drops by dl (cos^2 a - sin^2 a) / sin a (first
     // order: the middle joints move in, the upper links flatten).
    GeometryErrors e;
    for (auto& leg : e.legs) leg.lower_link_error_m = dl;
    ForwardSolver s(MechanismGeometry::with_errors(e));
    const ForwardResult r = s.solve(home);
    ASSERT_EQ(r.status, SolveStatus::ok);
    const double expected =
        dl * (std::sin(a) * std::sin(a) - std::cos(a) * std::cos(a)) / std::sin(a);
    EXPECT_NEAR(r.pose.position_m.z() - base.pose.position_m.z(), expected,
                0.01 * std::abs(expected));
    EXPECT_LE(rotation_angle(r.pose.rotation, Eigen::Matrix3d::Identity()), 1e-13);
  }
  {  // Lower hinges raised by dz: the whole mechanism rises by dz.
    GeometryErrors e;
    for (auto& leg : e.legs) leg.lower_hinge_offset_m = Eigen::Vector3d(0, 0, dl);
    ForwardSolver s(MechanismGeometry::with_errors(e));
    const ForwardResult r = s.solve(home);
    ASSERT_EQ(r.status, SolveStatus::ok);
    EXPECT_NEAR(r.pose.position_m.z() - base.pose.position_m.z(), dl, 1e-15);
    EXPECT_LE(max_beta_minus_alpha(r, home), 1e-12);
  }
  {  // Leg 1's lower link alone: the platform tilts, symmetrically about the xz-plane (legs 2 and
     // 3 are mirror images), by an amount linear in the error.
    const auto tilt = [&](double error_m) {
      GeometryErrors e;
      e.legs[0].lower_link_error_m = error_m;
      ForwardSolver s(MechanismGeometry::with_errors(e));
      const ForwardResult r = s.solve(home);
      EXPECT_EQ(r.status, SolveStatus::ok);
      EXPECT_NEAR(r.pose.rotation(1, 2), 0.0, 1e-13);
      EXPECT_NEAR(r.beta_rad[1], r.beta_rad[2], 1e-12);
      return r.pose.rotation(0, 2);  // Z_x
    };
    const double t1 = tilt(dl);
    EXPECT_GT(std::abs(t1), 1e-7);
    EXPECT_NEAR(tilt(2 * dl), 2 * t1, 0.01 * std::abs(t1));
    EXPECT_NEAR(tilt(-dl), -t1, 0.01 * std::abs(t1));
  }
}

// Mirror-symmetric errors (header of mechanism_geometry.hpp) keep beta = alpha; asymmetric ones
// do not.
TEST(PlantForwardSolver, MirrorSymmetricErrorsKeepBetaEqualAlpha) {
  std::mt19937_64 rng(17);
  std::normal_distribution<double> n(0.0, 1.0);
  GeometryErrors e;
  for (auto& leg : e.legs) {
    leg.lower_link_error_m = leg.upper_link_error_m = 1e-4 * n(rng);
    leg.lower_hinge_offset_m = 1e-4 * Eigen::Vector3d(n(rng), n(rng), n(rng));
    leg.upper_hinge_offset_m = leg.lower_hinge_offset_m;
    leg.upper_hinge_offset_m.z() = -leg.lower_hinge_offset_m.z();
    leg.lower_axis_tilt_rad = 1e-3 * Eigen::Vector2d(n(rng), n(rng));
    leg.upper_axis_tilt_rad = {-leg.lower_axis_tilt_rad[0], leg.lower_axis_tilt_rad[1]};
  }
  e.lower_hinge_radius_error_m = e.upper_hinge_radius_error_m = 1e-4;
  const MechanismGeometry g = MechanismGeometry::with_errors(e);
  ForwardSolver solver(g);
  const double home = solver.home_joint_angle_rad();
  std::uniform_real_distribution<double> offset(-1.5 * kDeg, 1.5 * kDeg);
  for (int k = 0; k < 50; ++k) {
    const JointAngles alpha{home + offset(rng), home + offset(rng), home + offset(rng)};
    const ForwardResult r = solver.solve(alpha);
    ASSERT_EQ(r.status, SolveStatus::ok);
    EXPECT_LE(max_beta_minus_alpha(r, alpha), 1e-10);
    const test::Mirror m = test::mirror_from_points({g.lower_middle_joint_m(0, alpha[0]),
                                                     g.lower_middle_joint_m(1, alpha[1]),
                                                     g.lower_middle_joint_m(2, alpha[2])});
    EXPECT_LE(test::angle_between(r.pose.rotation.col(2), m.boresight), 1e-10);
  }
  GeometryErrors asymmetric;
  asymmetric.legs[1].upper_link_error_m = 1e-5;
  ForwardSolver s(MechanismGeometry::with_errors(asymmetric));
  const ForwardResult r = s.solve({home, home, home});
  ASSERT_EQ(r.status, SolveStatus::ok);
  EXPECT_GT(max_beta_minus_alpha(r, {home, home, home}), 1e-5);
}

// Middle-joint offsets are walked like alpha: the warm walk lands where a cold solve of the
// geometry with those offsets does, a later solve without them keeps them, a failure restores the
// last good ones, and they move the joint as a fixed shift of the lower hinge would.
TEST(PlantForwardSolver, LinkEndOffsetsAreWalkedLikeAlpha) {
  const MechanismGeometry g = MechanismGeometry::nominal();
  ForwardSolver warm(g);
  const JointAngles start = ideal(kDefault, 20.0, 40.0);
  ASSERT_EQ(warm.solve(start).status, SolveStatus::ok);
  const LinkEndOffsets offsets = {Eigen::Vector3d(2e-5, -1e-5, 3e-5), Eigen::Vector3d(-4e-5, 0, 0),
                                  Eigen::Vector3d(0, 2e-5, -1e-5)};
  const JointAngles next = ideal(kDefault, 20.5, 41.0);
  const ForwardResult r = warm.solve(next, offsets);
  ASSERT_EQ(r.status, SolveStatus::ok);
  EXPECT_EQ(warm.geometry().link_end_offsets(), offsets);

  MechanismGeometry shifted = g;
  shifted.set_link_end_offsets(offsets);
  ForwardSolver cold(shifted);
  const ForwardResult c = cold.solve(next);
  ASSERT_EQ(c.status, SolveStatus::ok);
  expect_same_pose(r.pose, c.pose, 1e-13, 1e-14);
  // The same as moving each lower hinge by its offset turned into the base frame at next.
  GeometryErrors e;
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    e.legs[k].lower_hinge_offset_m = g.lower_link_frame_to_base(i, next[k], offsets[k]);
  }
  ForwardSolver hinges(MechanismGeometry::with_errors(e));
  const ForwardResult h = hinges.solve(next);
  ASSERT_EQ(h.status, SolveStatus::ok);
  expect_same_pose(r.pose, h.pose, 1e-13, 1e-14);
  EXPECT_GT(rotation_angle(r.pose.rotation, warm.solve(next, zero_vectors()).pose.rotation), 1e-5);

  // solve(alpha) keeps the geometry's offsets; a failed solve leaves the last good ones.
  ASSERT_EQ(warm.solve(next, offsets).status, SolveStatus::ok);
  EXPECT_EQ(warm.solve(start).status, SolveStatus::ok);
  EXPECT_EQ(warm.geometry().link_end_offsets(), offsets);
  const LinkEndOffsets huge = {Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d::Zero(),
                               Eigen::Vector3d::Zero()};
  EXPECT_NE(warm.solve(start, huge).status, SolveStatus::ok);
  EXPECT_EQ(warm.geometry().link_end_offsets(), offsets);
}

// A uniformly expanded mechanism is similar to the original about O: the same joint angles give
// the same rotation and every length scaled. set_geometry re-converges the warm start on it.
TEST(PlantForwardSolver, UniformExpansionScalesThePoseAndKeepsItsRotation) {
  GeometryErrors e;
  e.legs[0].lower_link_error_m = 4e-5;
  e.legs[1].upper_hinge_offset_m = {3e-5, -2e-5, 5e-5};
  e.legs[2].lower_axis_tilt_rad = {2e-4, -1e-4};
  e.upper_hinge_radius_error_m = -3e-5;
  e.boresight_offset_rad = {4e-4, -2e-4};
  const MechanismGeometry g = MechanismGeometry::with_errors(e);
  ForwardSolver solver(g);
  const JointAngles alpha = ideal(kDefault, 40.0, 250.0);
  const ForwardResult before = solver.solve(alpha);
  ASSERT_EQ(before.status, SolveStatus::ok);
  const double k = 1.0 + 23e-6 * 30.0;  // aluminium, 30 K
  const MechanismGeometry expanded = g.thermally_expanded({k, k, k}, {k, k, k});
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(expanded.leg(i).lower_link_m, k * g.leg(i).lower_link_m);
    EXPECT_DOUBLE_EQ(expanded.leg(i).upper_link_m, k * g.leg(i).upper_link_m);
    EXPECT_LT((expanded.leg(i).upper_hinge_m - k * g.leg(i).upper_hinge_m).norm(), 1e-17);
    EXPECT_EQ(expanded.leg(i).lower_axis, g.leg(i).lower_axis);
  }
  ASSERT_EQ(solver.set_geometry(expanded), SolveStatus::ok);
  const ForwardResult& warm = solver.last_good();
  ForwardSolver cold(expanded);
  const ForwardResult after = cold.solve(alpha);
  ASSERT_EQ(after.status, SolveStatus::ok);
  expect_same_pose(warm.pose, after.pose, 1e-14, 1e-15);
  EXPECT_LE(rotation_angle(after.pose.rotation, before.pose.rotation), 1e-14);
  EXPECT_NEAR((after.pose.position_m - k * before.pose.position_m).norm(), 0.0, 1e-15);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(after.beta_rad[i], before.beta_rad[i], 1e-14);
}

}  // namespace
}  // namespace zenith::plant
