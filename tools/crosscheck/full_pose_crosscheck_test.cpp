// The controller's full-geometry pose solver against the plant's general forward solver, on
// mechanisms as built: the same geometry written in each side's own terms, the plant drives α
// and reports its β and true boresight, the controller solves the pose from that β alone.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "controller/kinematics/full_pose_solver.hpp"
#include "controller/kinematics/inverse_kinematics.hpp"
#include "plant/kinematics/boresight.hpp"
#include "plant/kinematics/forward_solver.hpp"

namespace zenith {
namespace {

using ctl::deg_to_rad;

constexpr ctl::MountGeometry kMount = ctl::kDefaultMountGeometry;

double angle_between_rad(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

plant::GeometryErrors random_errors(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  plant::GeometryErrors e;
  for (plant::LegErrors& leg : e.legs) {
    leg.lower_hinge_offset_m = 3e-4 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    leg.upper_hinge_offset_m = 3e-4 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    leg.lower_axis_tilt_rad = deg_to_rad(0.2) * Eigen::Vector2d(u(rng), u(rng));
    leg.upper_axis_tilt_rad = deg_to_rad(0.2) * Eigen::Vector2d(u(rng), u(rng));
    leg.lower_link_error_m = 2e-4 * u(rng);
    leg.upper_link_error_m = 2e-4 * u(rng);
  }
  e.lower_hinge_radius_error_m = 2e-4 * u(rng);
  e.upper_hinge_radius_error_m = 2e-4 * u(rng);
  e.boresight_offset_rad = deg_to_rad(0.05) * Eigen::Vector2d(u(rng), u(rng));
  return e;
}

// The plant's geometry in the controller's terms: the numbers copied, nothing computed.
ctl::FullGeometryParams controller_terms(const plant::MechanismGeometry& g) {
  ctl::FullGeometryParams p;
  for (int i = 0; i < 3; ++i) {
    const plant::LegGeometry& leg = g.leg(i);
    p.legs[i] = {leg.lower_hinge_m,
                 leg.lower_axis,
                 leg.lower_link_m,
                 leg.upper_hinge_m,
                 leg.upper_axis,
                 leg.upper_link_m,
                 0.0};
  }
  p.boresight_offset_rad = g.boresight_offset_rad();
  return p;
}

TEST(FullPoseCrosscheck, SolvesThePlantsPoseFromItsBetaOnMountsAsBuilt) {
  std::mt19937_64 rng(20261223);
  std::uniform_real_distribution<double> az(0.0, ctl::kTwoPi), el(deg_to_rad(10.0), ctl::kPi / 2);
  for (int mount = 0; mount < 10; ++mount) {
    const plant::MechanismGeometry plant_geometry = plant::MechanismGeometry::with_errors(
        random_errors(rng), kMount.hinge_radius_m, kMount.link_length_m);
    plant::ForwardSolverConfig config;
    config.platform_separation_m = kMount.platform_separation_m;
    plant::ForwardSolver solver(plant_geometry, config);
    const ctl::FullGeometry geometry(controller_terms(plant_geometry));
    double worst_rad = 0.0;
    for (int k = 0; k < 200; ++k) {
      ctl::JointAngles alpha{};
      ASSERT_EQ(ctl::solve_ik(kMount, {}, {az(rng), el(rng)}, alpha), ctl::KinStatus::kOk);
      const plant::ForwardResult fk = solver.solve({alpha[0], alpha[1], alpha[2]});
      ASSERT_EQ(fk.status, plant::SolveStatus::ok);
      const ctl::JointAngles beta{fk.beta_rad[0], fk.beta_rad[1], fk.beta_rad[2]};
      ctl::PlatformPose warm;
      ASSERT_EQ(ctl::patent_pose(kMount, geometry, beta, warm), ctl::KinStatus::kOk);
      ctl::PoseSolution s;
      ASSERT_EQ(ctl::pose_from_beta(geometry, beta, warm, {}, s), ctl::KinStatus::kOk);
      EXPECT_LT((s.pose.position_m - fk.pose.position_m).norm(), 1e-9);
      EXPECT_LT((s.pose.rotation - fk.pose.rotation).norm(), 1e-9);
      worst_rad =
          std::max(worst_rad, angle_between_rad(ctl::rf_boresight(geometry, s.pose),
                                                plant::boresight_base(plant_geometry, fk.pose)));
      // And from the drives' side, the controller's pose_from_alpha finds the same pose.
      ctl::PoseSolution from_alpha;
      ASSERT_EQ(ctl::pose_from_alpha(geometry, alpha, warm, {}, from_alpha), ctl::KinStatus::kOk);
      EXPECT_LT((from_alpha.pose.position_m - fk.pose.position_m).norm(), 1e-9);
    }
    EXPECT_LT(worst_rad, 1e-9) << "mount " << mount;
  }
}

}  // namespace
}  // namespace zenith
