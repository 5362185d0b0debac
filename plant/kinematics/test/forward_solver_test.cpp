// Tests of the plant's forward solver against the independent mirror construction, finite
// differences and the physics of the error model; also its failure policy and real-time contract.
#include "plant/kinematics/forward_solver.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <atomic>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>
#include <stdexcept>

#include "plant/kinematics/boresight.hpp"
#include "plant/kinematics/nominal_geometry.hpp"
#include "plant/kinematics/test/forward_solver_test_support.hpp"
#include "plant/kinematics/test/kinematics_test_util.hpp"
#include "tools/testing/allocation_counter.hpp"

namespace zenith::plant {
namespace {

using test::Design;
using test::expect_same_pose;
using test::ideal;
using test::kDefault;
using test::kDeg;
using test::kFlat;
using test::kH;
using test::kL;
using test::kR;
using test::make_solver;
using test::max_beta_minus_alpha;
using test::rotation_angle;

// First-order move predicted by the tangent at (alpha, pose): |dp| + R |dphi| of -J^-1 F dalpha.
double tangent_move_m(const MechanismGeometry& g, const JointAngles& alpha,
                      const PlatformPose& pose, const JointAngles& next_alpha) {
  const LoopClosure lc = evaluate_loop_closure(g, alpha, pose);
  Eigen::Vector3d dalpha;
  for (std::size_t i = 0; i < 3; ++i) {
    dalpha[static_cast<Eigen::Index>(i)] = next_alpha[i] - alpha[i];
  }
  const Vector6d dx = -lc.jacobian.partialPivLu().solve(lc.d_residual_dalpha * dalpha);
  return dx.head<3>().norm() + g.nominal_hinge_radius_m() * dx.tail<3>().norm();
}

TEST(PlantForwardSolver, HomeIsTheMirrorOfTheBase) {
  ForwardSolver solver(MechanismGeometry::nominal());
  const double home = solver.home_joint_angle_rad();
  EXPECT_NEAR(home, std::asin(kH / (2 * kL)), 1e-15);
  const ForwardResult r = solver.solve({home, home, home});
  ASSERT_EQ(r.status, SolveStatus::ok);
  EXPECT_TRUE(r.has_solution);
  EXPECT_LE((r.pose.position_m - Eigen::Vector3d(0, 0, kH)).norm(), 1e-15);
  EXPECT_LE(rotation_angle(r.pose.rotation, Eigen::Matrix3d::Identity()), 1e-14);
  EXPECT_LE(max_beta_minus_alpha(r, {home, home, home}), 1e-13);
  EXPECT_LE(r.residual_norm_m, solver.config().residual_tolerance_m);
  EXPECT_GT(r.rcond, 0.0);
  EXPECT_TRUE(r.branch_ok);
}

// Thousands of random alpha around home, each a cold start: the solution must be the mirror
// construction (computed independently from the plane through the G's), beta = alpha.
TEST(PlantForwardSolver, NominalRandomAnglesGiveTheMirrorSolution) {
  std::mt19937_64 rng(20261212);
  std::uniform_real_distribution<double> offset(-25 * kDeg, 25 * kDeg);
  ForwardSolver solver(MechanismGeometry::nominal());
  const double home = solver.home_joint_angle_rad();
  constexpr int kSamples = 3000;
  int solved = 0;
  int near_singular = 0;
  int platform_below_base = 0;
  for (int k = 0; k < kSamples; ++k) {
    const JointAngles alpha{home + offset(rng), home + offset(rng), home + offset(rng)};
    solver.reset();
    const ForwardResult r = solver.solve(alpha);
    const test::Mirror m = test::nominal_mirror(kR, kL, alpha);
    if (m.centre_m.z() <= 0.0) {
      // The mirror puts the upper platform below the base: not the physical assembly.
      EXPECT_EQ(r.status, SolveStatus::branch_flipped) << k;
      ++platform_below_base;
      continue;
    }
    if (r.status == SolveStatus::near_singular) {
      ++near_singular;
      continue;
    }
    ASSERT_EQ(r.status, SolveStatus::ok) << "sample " << k << ": " << alpha[0] / kDeg << ", "
                                         << alpha[1] / kDeg << ", " << alpha[2] / kDeg;
    ++solved;
    EXPECT_LE(max_beta_minus_alpha(r, alpha), 1e-10) << k;
    EXPECT_LE(test::angle_between(r.pose.rotation.col(2), m.boresight), 1e-10) << k;
    EXPECT_LE(rotation_angle(r.pose.rotation, m.rotation), 1e-10) << k;
    EXPECT_LE((r.pose.position_m - m.centre_m).norm(), 1e-12) << k;
  }
  RecordProperty("solved", solved);
  RecordProperty("near_singular", near_singular);
  RecordProperty("platform_below_base", platform_below_base);
  EXPECT_GE(solved, 99 * (kSamples - platform_below_base) / 100);
  EXPECT_GE(solved, kSamples / 2);
}

TEST(PlantForwardSolver, JacobianMatchesFiniteDifferences) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  GeometryErrors e;
  for (auto& leg : e.legs) {
    leg.lower_hinge_offset_m = 1e-3 * Eigen::Vector3d(n(rng), n(rng), n(rng));
    leg.upper_hinge_offset_m = 1e-3 * Eigen::Vector3d(n(rng), n(rng), n(rng));
    leg.lower_axis_tilt_rad = 0.02 * Eigen::Vector2d(n(rng), n(rng));
    leg.upper_axis_tilt_rad = 0.02 * Eigen::Vector2d(n(rng), n(rng));
    leg.upper_link_error_m = 1e-3 * n(rng);
  }
  const MechanismGeometry g = MechanismGeometry::with_errors(e);
  const double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    const JointAngles alpha{0.3 * n(rng), 0.3 * n(rng), 0.3 * n(rng)};
    PlatformPose pose = home_pose(kH);
    Vector6d x;
    for (int k = 0; k < 3; ++k) x[k] = 0.01 * n(rng);
    for (int k = 3; k < 6; ++k) x[k] = 0.3 * n(rng);
    apply_pose_increment(pose, x);
    const LoopClosure lc = evaluate_loop_closure(g, alpha, pose);
    EXPECT_GT(lc.residual_m.norm(), 1e-6);  // not at a solution: all terms matter
    Matrix6d fd;
    for (int k = 0; k < 6; ++k) {
      Vector6d dx = Vector6d::Zero();
      dx[k] = h;
      PlatformPose plus = pose;
      PlatformPose minus = pose;
      apply_pose_increment(plus, dx);
      apply_pose_increment(minus, -dx);
      fd.col(k) = (evaluate_loop_closure(g, alpha, plus).residual_m -
                   evaluate_loop_closure(g, alpha, minus).residual_m) /
                  (2 * h);
    }
    EXPECT_LE((lc.jacobian - fd).cwiseAbs().maxCoeff(), 1e-8) << trial;
    Matrix63d fd_alpha;
    for (std::size_t k = 0; k < 3; ++k) {
      JointAngles plus = alpha;
      JointAngles minus = alpha;
      plus[k] += h;
      minus[k] -= h;
      fd_alpha.col(static_cast<Eigen::Index>(k)) =
          (evaluate_loop_closure(g, plus, pose).residual_m -
           evaluate_loop_closure(g, minus, pose).residual_m) /
          (2 * h);
    }
    EXPECT_LE((lc.d_residual_dalpha - fd_alpha).cwiseAbs().maxCoeff(), 1e-9) << trial;
  }
}

TEST(PlantForwardSolver, PoseIncrementStaysOnSO3) {
  PlatformPose pose;
  Vector6d x;
  x << 0.001, -0.002, 0.003, 0.4, -0.3, 0.2;
  for (int k = 0; k < 1000; ++k) apply_pose_increment(pose, x);
  EXPECT_LE((pose.rotation.transpose() * pose.rotation - Eigen::Matrix3d::Identity()).norm(),
            1e-14);
  EXPECT_NEAR(pose.rotation.determinant(), 1.0, 1e-14);
  // Left-multiplicative: one increment is exp([phi]x) R.
  PlatformPose one;
  one.rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d expected =
      Eigen::AngleAxisd(x.tail<3>().norm(), x.tail<3>().normalized()).toRotationMatrix() *
      one.rotation;
  apply_pose_increment(one, x);
  EXPECT_LE(rotation_angle(one.rotation, expected), 1e-15);
}

// A 1 kHz trajectory: one predictor-corrector step per tick, one or two Newton iterations, a
// pose that moves as the tangent predicts (no jumps), and the same answer as a cold solve.
TEST(PlantForwardSolver, WarmStartFollowsATrajectory) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  GeometryErrors e;
  for (auto& leg : e.legs) {
    leg.lower_link_error_m = 2e-6 * n(rng);
    leg.upper_hinge_offset_m = 2e-6 * Eigen::Vector3d(n(rng), n(rng), n(rng));
  }
  const MechanismGeometry g = MechanismGeometry::with_errors(e);
  ForwardSolver solver(g);
  const double home = solver.home_joint_angle_rad();
  const auto alpha_at = [&](int tick) {
    const double t_s = tick * 1e-3;
    JointAngles a{};
    for (std::size_t i = 0; i < 3; ++i) {
      a[i] = home +
             2.0 * kDeg * std::sin(2 * std::numbers::pi * 0.3 * t_s + 2.1 * static_cast<double>(i));
    }
    return a;
  };
  ForwardResult previous = solver.solve(alpha_at(0));
  ASSERT_EQ(previous.status, SolveStatus::ok);
  double max_zenith_deg = 0.0;
  for (int tick = 1; tick <= 5000; ++tick) {
    const JointAngles alpha = alpha_at(tick);
    const ForwardResult r = solver.solve(alpha);
    ASSERT_EQ(r.status, SolveStatus::ok) << tick;
    EXPECT_EQ(r.continuation_steps, 1);
    EXPECT_EQ(r.rejected_steps, 0);
    EXPECT_LE(r.iterations, 2) << tick;
    // Continuity: the pose moves as the tangent at the previous solution predicts, to first order.
    const double predicted =
        tangent_move_m(g, previous.solved_alpha_rad, previous.pose, r.solved_alpha_rad);
    const double move =
        (r.pose.position_m - previous.pose.position_m).norm() +
        g.nominal_hinge_radius_m() * rotation_angle(r.pose.rotation, previous.pose.rotation);
    EXPECT_NEAR(move, predicted, 1e-3 * predicted + 1e-12) << tick;
    max_zenith_deg = std::max(max_zenith_deg, true_boresight(g, r.pose).zenith_angle_deg);
    if (tick % 500 == 0) {
      ForwardSolver cold(g);
      const ForwardResult c = cold.solve(alpha);
      ASSERT_EQ(c.status, SolveStatus::ok);
      expect_same_pose(r.pose, c.pose, 1e-11, 1e-12);
    }
    previous = r;
  }
  EXPECT_GT(max_zenith_deg, 1.0);  // the trajectory does move the boresight
}

// Cold start far from home, and a large jump between calls, both end where a slow walk ends:
// nominal across the singular ring, and an erroneous mechanism on a mostly-plunge move.
TEST(PlantForwardSolver, ColdStartAndLargeJumpsMatchASlowWalk) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  GeometryErrors e;
  for (auto& leg : e.legs) leg.upper_hinge_offset_m = 1e-5 * Eigen::Vector3d(n(rng), n(rng), 0);
  struct Case {
    MechanismGeometry geometry;
    std::array<double, 3> offset_deg;
  };
  for (const Case& c : {Case{MechanismGeometry::nominal(), {3.0, -2.0, 1.0}},
                        Case{MechanismGeometry::with_errors(e), {3.5, 4.0, 4.5}}}) {
    ForwardSolver walker(c.geometry);
    const double home = walker.home_joint_angle_rad();
    JointAngles target{};
    for (std::size_t i = 0; i < 3; ++i) target[i] = home + c.offset_deg[i] * kDeg;
    ForwardResult walked = walker.solve({home, home, home});
    constexpr int kSteps = 900;  // 0.005 deg per step at most
    int near_singular = 0;
    for (int k = 1; k <= kSteps; ++k) {
      JointAngles a{};
      for (std::size_t i = 0; i < 3; ++i) a[i] = home + (target[i] - home) * k / kSteps;
      const ForwardResult r = walker.solve(a);
      if (r.status == SolveStatus::near_singular) {
        ++near_singular;  // next to the singular ring: not committed, the walk goes on
        continue;
      }
      ASSERT_EQ(r.status, SolveStatus::ok) << k;
      walked = r;
    }
    EXPECT_LT(near_singular, 20);
    ASSERT_EQ(walked.solved_alpha_rad, target);
    ForwardSolver cold(c.geometry);
    const ForwardResult cold_result = cold.solve(target);
    ASSERT_EQ(cold_result.status, SolveStatus::ok);
    EXPECT_GT(cold_result.continuation_steps, 1);
    expect_same_pose(cold_result.pose, walked.pose, 1e-10, 1e-12);

    ForwardSolver jumper(c.geometry);
    ASSERT_EQ(jumper.solve({home, home, home}).status, SolveStatus::ok);
    const ForwardResult j = jumper.solve(target);
    ASSERT_EQ(j.status, SolveStatus::ok);
    EXPECT_GT(j.continuation_steps, 1);
    expect_same_pose(j.pose, walked.pose, 1e-10, 1e-12);
  }
}

// The flat design has a forward singularity on its mirror branch: towards a leg it sits where the
// mid-plane passes that leg's lower hinge, zenith angle 2 asin(H / 2R). The solver must cross it
// on the mirror branch, reporting near_singular only next to it.
TEST(PlantForwardSolver, FlatDesignCrossesItsSingularRingOnTheMirrorBranch) {
  ForwardSolver solver = make_solver(kFlat);
  int near_singular = 0;
  double min_rcond = 1.0;
  double min_rcond_zenith_deg = 0.0;
  for (int k = 0; k <= 6000; ++k) {
    const double zenith_deg = 0.005 * k;
    const JointAngles alpha = ideal(kFlat, zenith_deg, 0.0);
    const ForwardResult r = solver.solve(alpha);
    if (r.status == SolveStatus::near_singular) {
      ++near_singular;
      continue;
    }
    ASSERT_EQ(r.status, SolveStatus::ok) << zenith_deg;
    EXPECT_LE(max_beta_minus_alpha(r, alpha), 1e-9) << zenith_deg;
    EXPECT_NEAR(true_boresight(solver.geometry(), r.pose).zenith_angle_deg, zenith_deg, 1e-8);
    if (r.rcond < min_rcond) {
      min_rcond = r.rcond;
      min_rcond_zenith_deg = zenith_deg;
    }
  }
  const double ring_deg = 2 * std::asin(kFlat.h_m / (2 * kFlat.r_m)) / kDeg;
  EXPECT_GT(near_singular, 0);
  EXPECT_LT(near_singular, 40);
  EXPECT_LT(min_rcond, 1e-3);
  EXPECT_NEAR(min_rcond_zenith_deg, ring_deg, 0.2);
  RecordProperty("near_singular_ticks", near_singular);
}

// The default design has no such ring: from zenith to el 10 deg at several azimuths the mirror
// branch stays well conditioned (docs/geometry.md: forward rcond 0.018 at el 10 deg).
TEST(PlantForwardSolver, DefaultDesignIsWellConditionedOverTheWorkspace) {
  for (double azimuth_deg : {0.0, 30.0, 60.0, 200.0}) {
    ForwardSolver solver = make_solver(kDefault);
    double min_rcond = 1.0;
    for (int k = 0; k <= 800; ++k) {
      const double zenith_deg = 0.1 * k;
      const JointAngles alpha = ideal(kDefault, zenith_deg, azimuth_deg);
      const ForwardResult r = solver.solve(alpha);
      ASSERT_EQ(r.status, SolveStatus::ok) << azimuth_deg << " " << zenith_deg;
      EXPECT_LE(max_beta_minus_alpha(r, alpha), 1e-10);
      min_rcond = std::min(min_rcond, r.rcond);
    }
    EXPECT_GT(min_rcond, 0.01) << azimuth_deg;
  }
}

// With a 0.1 mm asymmetric error the flat design's ring unfolds: along this path the mirror-like
// branch ends in a fold about 5 deg from zenith (no assembly within 15 deg of it beyond). The
// solver must report it and keep the last good pose, never jump to the distant assembly.
TEST(PlantForwardSolver, FoldIsReportedAndThePreviousSolutionKept) {
  GeometryErrors e;
  e.legs[0].lower_link_error_m = 1e-4;
  ForwardSolver solver = make_solver(kFlat, e);
  const MechanismGeometry& g = solver.geometry();
  ForwardResult last_ok;
  int first_failure = -1;
  Eigen::Vector3d previous_boresight = Eigen::Vector3d::UnitZ();
  for (int k = 0; k <= 3000; k += first_failure < 0 ? 1 : 41) {  // sparse past the fold
    const JointAngles alpha = ideal(kFlat, 0.005 * k, 0.0);
    const ForwardResult r = solver.solve(alpha);
    if (r.status == SolveStatus::ok) {
      ASSERT_LT(first_failure, 0) << "solved again past the fold at tick " << k;
      const Eigen::Vector3d b = boresight_base(g, r.pose);
      if (k > 0) {
        // Fast near the fold (the pose is a square-root function of alpha there), but never a
        // jump to the other assembly, some 15 deg away.
        EXPECT_LT(test::angle_between(b, previous_boresight), 1.0 * kDeg) << k;
      }
      previous_boresight = b;
      last_ok = r;
      continue;
    }
    EXPECT_TRUE(r.status == SolveStatus::not_converged || r.status == SolveStatus::near_singular)
        << to_string(r.status);
    EXPECT_TRUE(r.has_solution);
    EXPECT_EQ(r.pose.rotation, last_ok.pose.rotation);
    EXPECT_EQ(r.pose.position_m, last_ok.pose.position_m);
    EXPECT_EQ(r.beta_rad, last_ok.beta_rad);
    EXPECT_EQ(r.solved_alpha_rad, last_ok.solved_alpha_rad);
    if (first_failure < 0) first_failure = k;
  }
  ASSERT_GT(first_failure, 0);
  EXPECT_GT(0.005 * first_failure, 2.0);  // it does get some way first
  RecordProperty("fold_zenith_deg", std::to_string(0.005 * first_failure));
}

TEST(PlantForwardSolver, InvalidInputIsReportedNotPropagated) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  ForwardSolver solver(MechanismGeometry::nominal());
  // Before any solution: home pose, no solution flag, finite numbers.
  ForwardResult r = solver.solve({nan, 0.1, 0.1});
  EXPECT_EQ(r.status, SolveStatus::invalid_input);
  EXPECT_FALSE(r.has_solution);
  EXPECT_TRUE(r.pose.rotation.allFinite() && r.pose.position_m.allFinite());

  const double home = solver.home_joint_angle_rad();
  const ForwardResult good = solver.solve({home + 0.01, home, home - 0.01});
  ASSERT_EQ(good.status, SolveStatus::ok);
  for (const JointAngles& bad : {JointAngles{nan, home, home}, JointAngles{home, inf, home},
                                 JointAngles{home, home, -inf}, JointAngles{home, 4.0, home}}) {
    r = solver.solve(bad);
    EXPECT_EQ(r.status, SolveStatus::invalid_input);
    EXPECT_TRUE(r.has_solution);
    EXPECT_EQ(r.pose.position_m, good.pose.position_m);
    EXPECT_EQ(r.pose.rotation, good.pose.rotation);
    EXPECT_EQ(r.beta_rad, good.beta_rad);
    for (double b : r.beta_rad) EXPECT_TRUE(std::isfinite(b));
  }
  EXPECT_EQ(solver.last_good().solved_alpha_rad, good.solved_alpha_rad);
  EXPECT_EQ(solver.solve({home, home, home}).status, SolveStatus::ok);
}

TEST(PlantForwardSolver, LegsThatCannotCloseAreReported) {
  // Upper links at a tenth of their length: the upper hinge triangle cannot reach the middle
  // joints at all (checked here: | |Q_i - Q_j| - |G_i - G_j| | > 2 m).
  GeometryErrors short_links;
  for (auto& leg : short_links.legs) leg.upper_link_error_m = -0.9 * kL;
  ForwardSolver cold(MechanismGeometry::with_errors(short_links));
  const double home = cold.home_joint_angle_rad();
  const Eigen::Vector3d g0 = cold.geometry().lower_middle_joint_m(0, home);
  const Eigen::Vector3d g1 = cold.geometry().lower_middle_joint_m(1, home);
  const double q01 =
      (cold.geometry().leg(0).upper_hinge_m - cold.geometry().leg(1).upper_hinge_m).norm();
  ASSERT_GT(std::abs(q01 - (g0 - g1).norm()), 2 * cold.geometry().leg(0).upper_link_m);
  const ForwardResult r = cold.solve({home, home, home});
  EXPECT_TRUE(r.status == SolveStatus::not_converged || r.status == SolveStatus::near_singular)
      << to_string(r.status);
  EXPECT_FALSE(r.has_solution);
  EXPECT_TRUE(r.pose.rotation.allFinite() && r.pose.position_m.allFinite());

  // Past the fold of an erroneous flat mechanism (see FoldIsReported...): a jump there fails
  // and keeps the previous solution.
  GeometryErrors e;
  e.legs[0].lower_link_error_m = 1e-4;
  ForwardSolver solver = make_solver(kFlat, e);
  const ForwardResult good = solver.solve(ideal(kFlat, 2.0, 0.0));
  ASSERT_EQ(good.status, SolveStatus::ok);
  const ForwardResult far = solver.solve(ideal(kFlat, 20.0, 0.0));
  EXPECT_TRUE(far.status == SolveStatus::not_converged || far.status == SolveStatus::near_singular)
      << to_string(far.status);
  EXPECT_EQ(far.pose.position_m, good.pose.position_m);
  EXPECT_EQ(far.pose.rotation, good.pose.rotation);
  EXPECT_EQ(far.solved_alpha_rad, good.solved_alpha_rad);
  // And it is still usable from there.
  EXPECT_EQ(solver.solve(ideal(kFlat, 2.1, 0.0)).status, SolveStatus::ok);
}

TEST(PlantForwardSolver, SolveDoesNotAllocate) {
  ForwardSolver solver(MechanismGeometry::nominal());
  const double home = solver.home_joint_angle_rad();
  const long before = zenith::testing::allocation_count();
  ForwardResult r = solver.solve(ideal(kDefault, 30.0, 30.0));  // cold start, continuation
  for (int tick = 0; tick < 1000; ++tick)
    r = solver.solve(ideal(kDefault, 30.0 + 0.001 * tick, 30.0));
  r = solver.solve({std::numeric_limits<double>::quiet_NaN(), home, home});
  const LinkEndOffsets offsets = {Eigen::Vector3d(1e-5, 0, 0), Eigen::Vector3d(0, 1e-5, 0),
                                  Eigen::Vector3d(0, 0, 1e-5)};
  r = solver.solve(ideal(kDefault, 31.0, 30.0), offsets);
  (void)solver.set_geometry(MechanismGeometry::nominal().thermally_expanded(
      {1.0001, 1.0001, 1.0001}, {1.0002, 1.0001, 1.0}));
  solver.reset();
  r = solver.solve(ideal(kDefault, 60.0, 100.0));
  const long after = zenith::testing::allocation_count();
  EXPECT_EQ(after - before, 0);
  EXPECT_EQ(r.status, SolveStatus::ok);
  // The counter does count (the test can fail).
  auto* p = new int(3);
  EXPECT_GT(zenith::testing::allocation_count(), after);
  delete p;
}

TEST(PlantForwardSolver, RejectsInvalidConfig) {
  ForwardSolverConfig c;
  c.platform_separation_m = 2.0 * kL;
  EXPECT_THROW(ForwardSolver(MechanismGeometry::nominal(), c), std::invalid_argument);
  c = {};
  c.max_iterations = 0;
  EXPECT_THROW(ForwardSolver(MechanismGeometry::nominal(), c), std::invalid_argument);
  c = {};
  c.crossing_ratio = 1.5;
  EXPECT_THROW(ForwardSolver(MechanismGeometry::nominal(), c), std::invalid_argument);
  EXPECT_STREQ(to_string(SolveStatus::near_singular), "near_singular");
}

}  // namespace
}  // namespace zenith::plant
