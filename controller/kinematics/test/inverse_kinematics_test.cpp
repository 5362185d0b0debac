#include "controller/kinematics/inverse_kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace zenith::ctl {
namespace {

constexpr MountGeometry kGeometry = kDefaultMountGeometry;

// The lower-link formula of the patent, written out again here so the test checks the
// closed-form solution against the defining equations rather than against itself.
Vec3 middle_joint(int leg, double alpha_rad) {
  const double theta = deg_to_rad(120.0 * leg);
  const Vec3 e(std::cos(theta), std::sin(theta), 0.0);
  return kGeometry.hinge_radius_m * e +
         kGeometry.link_length_m * (-std::cos(alpha_rad) * e + std::sin(alpha_rad) * Vec3::UnitZ());
}

Pointing random_pointing(std::mt19937_64& rng, double min_el_deg = 10.0) {
  std::uniform_real_distribution<double> az(0.0, kTwoPi), el(deg_to_rad(min_el_deg), kPi / 2);
  return {az(rng), el(rng)};
}

TEST(InverseKinematics, HomePoseIsAsinHOver2L) {
  JointAngles alpha{};
  ASSERT_EQ(solve_ik(kGeometry, {}, {0.0, kPi / 2}, alpha), KinStatus::kOk);
  for (double a : alpha) EXPECT_NEAR(a, home_joint_angle_rad(kGeometry), 1e-15);
  EXPECT_NEAR(home_joint_angle_rad(kGeometry), std::asin(0.330 / 0.600), 1e-15);
}

TEST(InverseKinematics, MiddleJointsLieOnTheMidPlane) {
  std::mt19937_64 rng(11);
  for (int i = 0; i < 5000; ++i) {
    const Pointing p = random_pointing(rng);
    JointAngles alpha{};
    ASSERT_EQ(solve_ik(kGeometry, {}, p, alpha), KinStatus::kOk)
        << "az " << rad_to_deg(p.az_rad) << " el " << rad_to_deg(p.el_rad);
    const Vec3 n = mid_plane_normal_from_boresight(boresight_from_pointing(p));
    for (int leg = 0; leg < 3; ++leg) {
      EXPECT_NEAR(n.dot(middle_joint(leg, alpha[leg])), 0.5 * kGeometry.platform_separation_m,
                  1e-15);
    }
  }
}

TEST(InverseKinematics, RotatingAzimuthBy120DegreesPermutesTheLegs) {
  std::mt19937_64 rng(12);
  for (int i = 0; i < 500; ++i) {
    const Pointing p = random_pointing(rng);
    JointAngles a{}, b{};
    ASSERT_EQ(solve_ik(kGeometry, {}, p, a), KinStatus::kOk);
    ASSERT_EQ(solve_ik(kGeometry, {}, {wrap_two_pi(p.az_rad + deg_to_rad(120.0)), p.el_rad}, b),
              KinStatus::kOk);
    EXPECT_NEAR(b[1], a[0], 1e-12);
    EXPECT_NEAR(b[2], a[1], 1e-12);
    EXPECT_NEAR(b[0], a[2], 1e-12);
  }
}

TEST(InverseKinematics, JacobianMatchesFiniteDifferences) {
  std::mt19937_64 rng(13);
  const double h = 1e-7;
  for (int i = 0; i < 500; ++i) {
    const Vec3 b = boresight_from_pointing(random_pointing(rng));
    const Vec3 n = mid_plane_normal_from_boresight(b);
    JointAngles alpha{};
    ASSERT_EQ(ik_from_normal(kGeometry, n, alpha), KinStatus::kOk);
    const auto j = ik_jacobian(kGeometry, n, alpha);
    for (int k = 0; k < 2; ++k) {
      Vec2 step = Vec2::Zero();
      step[k] = h;
      JointAngles plus{}, minus{};
      ASSERT_EQ(ik_from_normal(kGeometry,
                               mid_plane_normal_from_boresight(offset_boresight(b, step)), plus),
                KinStatus::kOk);
      ASSERT_EQ(ik_from_normal(kGeometry,
                               mid_plane_normal_from_boresight(offset_boresight(b, -step)), minus),
                KinStatus::kOk);
      for (int leg = 0; leg < 3; ++leg) {
        EXPECT_NEAR(j(leg, k), (plus[leg] - minus[leg]) / (2 * h), 1e-6);
      }
    }
  }
}

TEST(InverseKinematics, ExactlyZenithAndAnyAzimuth) {
  JointAngles first{};
  ASSERT_EQ(solve_ik(kGeometry, {}, {0.0, kPi / 2}, first), KinStatus::kOk);
  for (double az_deg : {0.0, 45.0, 180.0, 359.999}) {
    JointAngles alpha{};
    ASSERT_EQ(solve_ik(kGeometry, {}, {deg_to_rad(az_deg), kPi / 2}, alpha), KinStatus::kOk);
    for (int leg = 0; leg < 3; ++leg) EXPECT_NEAR(alpha[leg], first[leg], 1e-12);
  }
}

TEST(InverseKinematics, WholeRequiredWorkspaceIsInsideTheLimits) {
  // Required workspace: elevation 10°..90° at every azimuth, with the margins of WorkspaceLimits.
  for (double el_deg = 10.0; el_deg <= 90.0; el_deg += 1.0) {
    for (double az_deg = 0.0; az_deg < 360.0; az_deg += 2.0) {
      JointAngles alpha{};
      WorkspaceMargins m;
      EXPECT_EQ(solve_ik(kGeometry, {}, {deg_to_rad(az_deg), deg_to_rad(el_deg)}, alpha, &m),
                KinStatus::kOk)
          << "az " << az_deg << " el " << el_deg << " transmission " << m.min_leg_transmission()
          << " radius " << m.min_middle_radius_m() << " condition " << m.condition;
    }
  }
}

TEST(InverseKinematics, BelowTheLimitAndUnreachableAreErrorsNotNaN) {
  const JointAngles untouched{7.0, 7.0, 7.0};
  JointAngles alpha = untouched;
  EXPECT_EQ(solve_ik(kGeometry, {}, {0.0, deg_to_rad(5.0)}, alpha),
            KinStatus::kBelowElevationLimit);
  WorkspaceLimits no_limits{.min_elevation_rad = -kPi / 2,
                            .min_leg_transmission = 0.0,
                            .min_middle_radius_m = -1.0,
                            .max_condition = 1e300,
                            .min_forward_rcond = 0.0};
  // Far below the horizon some leg cannot reach the mid-plane at all.
  EXPECT_EQ(solve_ik(kGeometry, no_limits, {0.0, deg_to_rad(-60.0)}, alpha),
            KinStatus::kUnreachable);
  EXPECT_EQ(solve_ik(kGeometry, no_limits, {0.0, std::numeric_limits<double>::quiet_NaN()}, alpha),
            KinStatus::kInvalidInput);
  EXPECT_EQ(solve_ik(kGeometry, no_limits, {std::numeric_limits<double>::infinity(), 1.0}, alpha),
            KinStatus::kInvalidInput);
  EXPECT_EQ(solve_ik(kGeometry, no_limits, {0.0, 2.0}, alpha), KinStatus::kInvalidInput);
  EXPECT_EQ(ik_from_normal(kGeometry, Vec3(0.0, 0.0, -1.0), alpha), KinStatus::kInvalidInput);
  EXPECT_EQ(ik_from_normal(kGeometry, Vec3(0.0, 0.0, 2.0), alpha), KinStatus::kInvalidInput);
  EXPECT_EQ(alpha, untouched);
}

TEST(InverseKinematics, IllConditionedBeforeUnreachable) {
  // Walking down in elevation towards the edge, the margins stop the IK before a leg is lost:
  // there is a band that is reachable but refused.
  WorkspaceLimits limits{.min_elevation_rad = -kPi / 2};
  bool saw_ill_conditioned = false;
  for (double el_deg = 10.0; el_deg > -60.0; el_deg -= 0.25) {
    JointAngles alpha{};
    const KinStatus s = solve_ik(kGeometry, limits, {deg_to_rad(180.0), deg_to_rad(el_deg)}, alpha);
    if (s == KinStatus::kIllConditioned) saw_ill_conditioned = true;
    if (s == KinStatus::kUnreachable) {
      EXPECT_TRUE(saw_ill_conditioned) << "unreachable at el " << el_deg << " without a margin";
      return;
    }
    EXPECT_TRUE(s == KinStatus::kOk || s == KinStatus::kIllConditioned) << to_string(s);
  }
  EXPECT_TRUE(saw_ill_conditioned);
}

TEST(InverseKinematics, MarginsAtHome) {
  const Vec3 n = Vec3::UnitZ();
  JointAngles alpha{};
  ASSERT_EQ(ik_from_normal(kGeometry, n, alpha), KinStatus::kOk);
  const WorkspaceMargins m = workspace_margins(kGeometry, n, alpha);
  const double a0 = home_joint_angle_rad(kGeometry);
  for (int leg = 0; leg < 3; ++leg) {
    EXPECT_NEAR(m.leg_transmission[leg], std::cos(a0), 1e-14);
    EXPECT_NEAR(m.middle_radius_m[leg], std::abs(0.100 - 0.300 * std::cos(a0)), 1e-14);
  }
  EXPECT_GT(m.condition, 1.0);
  EXPECT_LT(m.condition, WorkspaceLimits{}.max_condition);
}

TEST(MountGeometry, ValidateNamesTheField) {
  EXPECT_EQ(validate(kDefaultMountGeometry), "");
  MountGeometry g;
  g.link_length_m = -1.0;
  EXPECT_NE(validate(g).find("link_length_m"), std::string::npos);
  g = {};
  g.platform_separation_m = 0.7;  // > 2L
  EXPECT_NE(validate(g).find("platform_separation_m"), std::string::npos);
}

}  // namespace
}  // namespace zenith::ctl
