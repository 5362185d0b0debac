// The controller's closed-form kinematics against the plant's independent general solver.
// Ideal geometry: IK → plant FK must return the command, β must equal α, and the patent's
// estimator on the plant's β must return the plant's true pointing. With mechanical errors: the
// estimator is blind to drive-side errors and sees asymmetric geometry errors; the figures
// printed here are recorded in docs/kinematics-errors.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "controller/kinematics/estimator.hpp"
#include "controller/kinematics/forward_conditioning.hpp"
#include "controller/kinematics/inverse_kinematics.hpp"
#include "plant/kinematics/boresight.hpp"
#include "plant/kinematics/forward_solver.hpp"

namespace zenith {
namespace {

using ctl::deg_to_rad;
using ctl::rad_to_deg;

constexpr ctl::MountGeometry kMount = ctl::kDefaultMountGeometry;

ctl::Pointing random_pointing(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> az(0.0, ctl::kTwoPi), el(deg_to_rad(10.0), ctl::kPi / 2);
  return {az(rng), el(rng)};
}

plant::JointAngles to_plant(const ctl::JointAngles& a) { return {a[0], a[1], a[2]}; }
ctl::JointAngles to_ctl(const plant::JointAngles& a) { return {a[0], a[1], a[2]}; }

// Great-circle angle between two unit vectors, computed here rather than borrowed from a side.
double angle_between_rad(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

plant::ForwardSolver nominal_solver() {
  plant::ForwardSolverConfig config;
  config.platform_separation_m = kMount.platform_separation_m;
  return plant::ForwardSolver(
      plant::MechanismGeometry::nominal(kMount.hinge_radius_m, kMount.link_length_m), config);
}

TEST(Crosscheck, BothSidesShareTheDefaultGeometry) {
  EXPECT_EQ(plant::nominal::kHingeRadius_m, kMount.hinge_radius_m);
  EXPECT_EQ(plant::nominal::kLinkLength_m, kMount.link_length_m);
  EXPECT_EQ(plant::nominal::kPlatformSeparation_m, kMount.platform_separation_m);
}

// IK then plant FK returns the commanded pointing; β equals α; the estimator returns the truth.
// One warm solver follows a random sequence (continuation across jumps), so each pose is also a
// test of staying on the physical branch.
TEST(Crosscheck, IdealGeometryRoundTripsOverThousandsOfPoses) {
  std::mt19937_64 rng(20261212);
  plant::ForwardSolver solver = nominal_solver();
  double worst_pointing_rad = 0, worst_beta_rad = 0, worst_estimate_rad = 0;
  for (int i = 0; i < 4000; ++i) {
    const ctl::Pointing cmd = random_pointing(rng);
    ctl::JointAngles alpha{};
    ASSERT_EQ(ctl::solve_ik(kMount, {}, cmd, alpha), ctl::KinStatus::kOk);
    const plant::ForwardResult fk = solver.solve(to_plant(alpha));
    ASSERT_EQ(fk.status, plant::SolveStatus::ok)
        << "pose " << i << ": " << plant::to_string(fk.status) << " az " << rad_to_deg(cmd.az_rad)
        << " el " << rad_to_deg(cmd.el_rad);
    const Eigen::Vector3d truth = plant::boresight_base(solver.geometry(), fk.pose);
    worst_pointing_rad =
        std::max(worst_pointing_rad, angle_between_rad(truth, ctl::boresight_from_pointing(cmd)));
    for (int leg = 0; leg < 3; ++leg) {
      worst_beta_rad = std::max(worst_beta_rad, std::abs(fk.beta_rad[leg] - alpha[leg]));
    }
    ctl::PointingEstimate est;
    ASSERT_EQ(ctl::estimate_pointing(kMount, to_ctl(fk.beta_rad), est), ctl::KinStatus::kOk);
    worst_estimate_rad = std::max(worst_estimate_rad, angle_between_rad(truth, est.boresight));
  }
  EXPECT_LE(worst_pointing_rad, 1e-9);
  EXPECT_LE(worst_beta_rad, 1e-9);
  EXPECT_LE(worst_estimate_rad, 1e-9);
  std::printf(
      "ideal: worst pointing %.3g rad, worst |beta-alpha| %.3g rad, worst estimate %.3g rad\n",
      worst_pointing_rad, worst_beta_rad, worst_estimate_rad);
}

// The controller's closed-form forward conditioning at the symmetric pose and the plant solver's
// conditioning at its solution are the same figure, computed independently.
TEST(Crosscheck, ForwardConditioningAgreesWithThePlantSolver) {
  std::mt19937_64 rng(99);
  plant::ForwardSolver solver = nominal_solver();
  for (int i = 0; i < 500; ++i) {
    const ctl::Pointing cmd = random_pointing(rng);
    const ctl::Vec3 n = ctl::mid_plane_normal_from_boresight(ctl::boresight_from_pointing(cmd));
    ctl::JointAngles alpha{};
    ASSERT_EQ(ctl::ik_from_normal(kMount, n, alpha), ctl::KinStatus::kOk);
    const plant::ForwardResult fk = solver.solve(to_plant(alpha));
    ASSERT_EQ(fk.status, plant::SolveStatus::ok);
    const double controller_rcond = ctl::forward_rcond(kMount, n, alpha);
    EXPECT_NEAR(fk.rcond, controller_rcond, 1e-6 * controller_rcond + 1e-12);
  }
}

TEST(Crosscheck, ExactlyZenithAndTheWorkspaceEdge) {
  plant::ForwardSolver solver = nominal_solver();
  for (double el_deg : {90.0, 10.0}) {
    for (double az_deg = 0.0; az_deg < 360.0; az_deg += 15.0) {
      const ctl::Pointing cmd{deg_to_rad(az_deg), deg_to_rad(el_deg)};
      ctl::JointAngles alpha{};
      ASSERT_EQ(ctl::solve_ik(kMount, {}, cmd, alpha), ctl::KinStatus::kOk);
      solver.reset();  // cold start each time: the walk from home must find the same branch
      const plant::ForwardResult fk = solver.solve(to_plant(alpha));
      ASSERT_EQ(fk.status, plant::SolveStatus::ok) << az_deg << " " << el_deg;
      const plant::Pointing truth = plant::true_boresight(solver.geometry(), fk.pose);
      EXPECT_NEAR(truth.elevation_deg, el_deg, 1e-7);
      if (el_deg < 90.0) {
        EXPECT_NEAR(std::remainder(truth.azimuth_deg - az_deg, 360.0), 0.0, 1e-7);
      }
      ctl::PointingEstimate est;
      ASSERT_EQ(ctl::estimate_pointing(kMount, to_ctl(fk.beta_rad), est), ctl::KinStatus::kOk);
      EXPECT_NEAR(rad_to_deg(est.pointing.el_rad), el_deg, 1e-7);
    }
  }
}

// Drive-side errors (zero offsets, backlash, transmission error) move the real α away from the
// commanded α. The joint-space loop cannot see that; the estimator from β sees the real pose.
TEST(Crosscheck, EstimatorIsBlindToDriveSideErrors) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> drive_error(deg_to_rad(-0.1), deg_to_rad(0.1));
  plant::ForwardSolver solver = nominal_solver();
  double worst_joint_space_deg = 0, worst_estimate_deg = 0;
  for (int i = 0; i < 2000; ++i) {
    const ctl::Pointing cmd = random_pointing(rng);
    ctl::JointAngles alpha{};
    ASSERT_EQ(ctl::solve_ik(kMount, {}, cmd, alpha), ctl::KinStatus::kOk);
    plant::JointAngles real = to_plant(alpha);
    for (double& a : real) a += drive_error(rng);
    const plant::ForwardResult fk = solver.solve(real);
    ASSERT_EQ(fk.status, plant::SolveStatus::ok);
    const Eigen::Vector3d truth = plant::boresight_base(solver.geometry(), fk.pose);
    worst_joint_space_deg =
        std::max(worst_joint_space_deg,
                 rad_to_deg(angle_between_rad(truth, ctl::boresight_from_pointing(cmd))));
    ctl::PointingEstimate est;
    ASSERT_EQ(ctl::estimate_pointing(kMount, to_ctl(fk.beta_rad), est), ctl::KinStatus::kOk);
    worst_estimate_deg =
        std::max(worst_estimate_deg, rad_to_deg(angle_between_rad(truth, est.boresight)));
  }
  EXPECT_GT(worst_joint_space_deg, 0.1) << "±0.1° drive errors must show in joint-space pointing";
  EXPECT_LE(worst_estimate_deg, 1e-7);
  std::printf(
      "drive-side ±0.1°: joint-space pointing error up to %.4f°, estimator error up to %.3g°\n",
      worst_joint_space_deg, worst_estimate_deg);
}

struct ErrorFigures {
  double rms_deg = 0;
  double max_deg = 0;
  double max_deg_el_above_60 = 0;  // near zenith
  double max_deg_el_below_40 = 0;  // far from zenith (tilt ≥ 50°)
};

// Estimator error over the workspace for one erroneous mechanism. The mechanism is driven to the
// IK's α (so it points roughly as commanded); what is measured is estimate against truth.
ErrorFigures estimator_error(const plant::GeometryErrors& errors, std::uint64_t seed) {
  plant::ForwardSolverConfig config;
  config.platform_separation_m = kMount.platform_separation_m;
  plant::ForwardSolver solver(
      plant::MechanismGeometry::with_errors(errors, kMount.hinge_radius_m, kMount.link_length_m),
      config);
  std::mt19937_64 rng(seed);
  ErrorFigures f;
  double sum2 = 0;
  int n = 0;
  for (int i = 0; i < 1500; ++i) {
    const ctl::Pointing cmd = random_pointing(rng);
    ctl::JointAngles alpha{};
    if (ctl::solve_ik(kMount, {}, cmd, alpha) != ctl::KinStatus::kOk) continue;
    const plant::ForwardResult fk = solver.solve(to_plant(alpha));
    EXPECT_EQ(fk.status, plant::SolveStatus::ok);
    if (fk.status != plant::SolveStatus::ok) continue;
    const Eigen::Vector3d truth = plant::boresight_base(solver.geometry(), fk.pose);
    ctl::PointingEstimate est;
    if (ctl::estimate_pointing(kMount, to_ctl(fk.beta_rad), est) != ctl::KinStatus::kOk) continue;
    const double e = rad_to_deg(angle_between_rad(truth, est.boresight));
    sum2 += e * e;
    ++n;
    f.max_deg = std::max(f.max_deg, e);
    const double el_deg = rad_to_deg(cmd.el_rad);
    if (el_deg > 60) f.max_deg_el_above_60 = std::max(f.max_deg_el_above_60, e);
    if (el_deg < 40) f.max_deg_el_below_40 = std::max(f.max_deg_el_below_40, e);
  }
  EXPECT_GT(n, 1400);
  f.rms_deg = std::sqrt(sum2 / std::max(n, 1));
  return f;
}

void print(const char* name, const ErrorFigures& f) {
  std::printf("%-44s rms %.4f°  max %.4f°  (el>60: %.4f°, el<40: %.4f°)\n", name, f.rms_deg,
              f.max_deg, f.max_deg_el_above_60, f.max_deg_el_below_40);
}

// Asymmetric errors: a leg's lower and upper links differ, or the lower and upper hinge radii
// differ. The estimator assumes symmetry, so these show through (DESIGN.md §2's table).
TEST(Crosscheck, EstimatorSeesAsymmetricGeometryErrors) {
  plant::GeometryErrors one_link;
  one_link.legs[0].lower_link_error_m = 1e-4;  // 0.1 mm on one lower link
  const ErrorFigures link = estimator_error(one_link, 31);
  print("leg 1 lower link +0.1 mm", link);
  EXPECT_GT(link.max_deg, 1e-3);
  EXPECT_LT(link.max_deg, 1.0);

  plant::GeometryErrors radius;
  radius.lower_hinge_radius_error_m = 1e-4;  // lower hinge circle 0.1 mm larger than the upper
  const ErrorFigures rad = estimator_error(radius, 32);
  print("lower hinge radius +0.1 mm", rad);
  EXPECT_GT(rad.max_deg, 1e-3);

  // Random asymmetric draw: every link ±0.1 mm, every hinge ±0.1 mm in each axis.
  std::mt19937_64 rng(33);
  std::uniform_real_distribution<double> mm(-1e-4, 1e-4);
  plant::GeometryErrors random;
  for (auto& leg : random.legs) {
    leg.lower_link_error_m = mm(rng);
    leg.upper_link_error_m = mm(rng);
    leg.lower_hinge_offset_m = {mm(rng), mm(rng), mm(rng)};
    leg.upper_hinge_offset_m = {mm(rng), mm(rng), mm(rng)};
  }
  const ErrorFigures rnd = estimator_error(random, 34);
  print("random ±0.1 mm links and hinges", rnd);
  EXPECT_GT(rnd.max_deg, 1e-3);
  EXPECT_LT(rnd.max_deg, 2.0);
}

// Mirror-symmetric errors keep β = α, but the estimator still uses the nominal R and L, so a
// symmetric length error is not free either: measured, not assumed.
TEST(Crosscheck, SymmetricErrorsKeepBetaEqualAlpha) {
  plant::GeometryErrors sym;
  for (auto& leg : sym.legs) {
    leg.lower_link_error_m = 1e-4;
    leg.upper_link_error_m = 1e-4;
  }
  plant::ForwardSolverConfig config;
  config.platform_separation_m = kMount.platform_separation_m;
  plant::ForwardSolver solver(
      plant::MechanismGeometry::with_errors(sym, kMount.hinge_radius_m, kMount.link_length_m),
      config);
  std::mt19937_64 rng(41);
  for (int i = 0; i < 500; ++i) {
    ctl::JointAngles alpha{};
    ASSERT_EQ(ctl::solve_ik(kMount, {}, random_pointing(rng), alpha), ctl::KinStatus::kOk);
    const plant::ForwardResult fk = solver.solve(to_plant(alpha));
    ASSERT_EQ(fk.status, plant::SolveStatus::ok);
    for (int leg = 0; leg < 3; ++leg) EXPECT_NEAR(fk.beta_rad[leg], alpha[leg], 1e-9);
  }
  const ErrorFigures f = estimator_error(sym, 42);
  print("all six links +0.1 mm (symmetric)", f);
  EXPECT_LT(f.max_deg, 0.5);
}

}  // namespace
}  // namespace zenith
