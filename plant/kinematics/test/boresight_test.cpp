// Tests of the true-boresight conventions: azimuth from x towards y in [0, 360), elevation =
// 90 - zenith angle, azimuth 0 at exactly zenith, reflector offset, and agreement with DESIGN.md's
// mirror statement (zenith angle = twice the mid-plane tilt, same azimuth).
#include "plant/kinematics/boresight.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "plant/kinematics/forward_solver.hpp"
#include "plant/kinematics/nominal_geometry.hpp"
#include "plant/kinematics/test/kinematics_test_util.hpp"

namespace zenith::plant {
namespace {

using test::kDeg;

struct DirectionCase {
  Eigen::Vector3d direction;
  double azimuth_deg;
  double elevation_deg;
};

TEST(PlantBoresight, AzimuthElevationConventions) {
  const double s = std::sqrt(0.5);
  const DirectionCase cases[] = {
      {{0, 0, 1}, 0.0, 90.0},   {{1, 0, 0}, 0.0, 0.0},
      {{0, 1, 0}, 90.0, 0.0},   {{-1, 0, 0}, 180.0, 0.0},
      {{0, -1, 0}, 270.0, 0.0}, {{s, s, 1.0}, 45.0, 45.0},
      {{1, -1, 0}, 315.0, 0.0}, {{0, 0, -1}, 0.0, -90.0},
      {{2, 0, 0}, 0.0, 0.0},    {{0.5, 0, std::sqrt(3) / 2}, 0.0, 60.0},
  };
  for (const auto& c : cases) {
    const Pointing p = pointing_of(c.direction);
    EXPECT_NEAR(p.azimuth_deg, c.azimuth_deg, 1e-12) << c.direction.transpose();
    EXPECT_NEAR(p.elevation_deg, c.elevation_deg, 1e-12) << c.direction.transpose();
    EXPECT_NEAR(p.zenith_angle_deg, 90.0 - c.elevation_deg, 1e-12);
    EXPECT_NEAR(p.direction_base.norm(), 1.0, 1e-15);
  }
}

TEST(PlantBoresight, AzimuthStaysBelow360) {
  // atan2 of a tiny negative y gives -0 deg + 360 = 360 in doubles: must wrap to 0.
  const Pointing p = pointing_of({1.0, -1e-20, 0.0});
  EXPECT_GE(p.azimuth_deg, 0.0);
  EXPECT_LT(p.azimuth_deg, 360.0);
  const Pointing q = pointing_of({1.0, -1e-9, 0.1});
  EXPECT_LT(q.azimuth_deg, 360.0);
  EXPECT_GT(q.azimuth_deg, 359.0);
}

TEST(PlantBoresight, DegenerateDirectionIsNaN) {
  const Pointing p = pointing_of(Eigen::Vector3d::Zero());
  EXPECT_TRUE(std::isnan(p.azimuth_deg));
  EXPECT_TRUE(std::isnan(p.elevation_deg));
}

TEST(PlantBoresight, PoseAndReflectorOffset) {
  PlatformPose pose;
  pose.rotation = Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Pointing p = true_boresight(MechanismGeometry::nominal(), pose);
  EXPECT_NEAR(p.azimuth_deg, 0.0, 1e-12);
  EXPECT_NEAR(p.elevation_deg, 60.0, 1e-12);

  // Offset about X by +ox turns Z towards -Y: azimuth 270, zenith angle ox.
  GeometryErrors e;
  e.boresight_offset_rad = {0.01, 0.0};
  const Pointing q = true_boresight(MechanismGeometry::with_errors(e), PlatformPose{});
  EXPECT_NEAR(q.azimuth_deg, 270.0, 1e-9);
  EXPECT_NEAR(q.zenith_angle_deg, 0.01 / kDeg, 1e-9);
  e.boresight_offset_rad = {0.0, 0.01};
  const Pointing r = true_boresight(MechanismGeometry::with_errors(e), PlatformPose{});
  EXPECT_NEAR(r.azimuth_deg, 0.0, 1e-9);
  EXPECT_NEAR(r.zenith_angle_deg, 0.01 / kDeg, 1e-9);
}

TEST(PlantBoresight, MirrorSolutionPointsTwiceTheMidPlaneTilt) {
  ForwardSolver solver(MechanismGeometry::nominal());
  const double home = solver.home_joint_angle_rad();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> offset(-1.0 * kDeg, 1.0 * kDeg);
  int checked = 0;
  for (int k = 0; k < 200; ++k) {
    const JointAngles alpha{home + offset(rng), home + offset(rng), home + offset(rng)};
    const ForwardResult r = solver.solve(alpha);
    if (r.status != SolveStatus::ok) continue;
    const test::Mirror m =
        test::nominal_mirror(nominal::kHingeRadius_m, nominal::kLinkLength_m, alpha);
    const Pointing b = true_boresight(solver.geometry(), r.pose);
    const Pointing n = pointing_of(m.n);
    EXPECT_NEAR(b.zenith_angle_deg, 2.0 * n.zenith_angle_deg, 1e-9);
    if (n.zenith_angle_deg > 1e-3) {
      EXPECT_NEAR(std::remainder(b.azimuth_deg - n.azimuth_deg, 360.0), 0.0, 1e-7);
    }
    ++checked;
  }
  EXPECT_GT(checked, 190);
}

}  // namespace
}  // namespace zenith::plant
