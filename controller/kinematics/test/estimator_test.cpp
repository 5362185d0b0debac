#include "controller/kinematics/estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "controller/kinematics/inverse_kinematics.hpp"

namespace zenith::ctl {
namespace {

constexpr MountGeometry kGeometry = kDefaultMountGeometry;

// In ideal motion β = α, so IK followed by the estimator must give the command back. (The
// independent check against the plant's general forward solver is in tools/crosscheck.)
TEST(Estimator, InvertsTheIdealInverseKinematics) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> az(0.0, kTwoPi), el(deg_to_rad(10.0), kPi / 2);
  for (int i = 0; i < 5000; ++i) {
    const Pointing p{az(rng), el(rng)};
    JointAngles alpha{};
    ASSERT_EQ(solve_ik(kGeometry, {}, p, alpha), KinStatus::kOk);
    PointingEstimate est;
    ASSERT_EQ(estimate_pointing(kGeometry, alpha, est), KinStatus::kOk);
    EXPECT_LT(great_circle_rad(est.boresight, boresight_from_pointing(p)), 1e-12);
    EXPECT_NEAR(est.pointing.el_rad, p.el_rad, 1e-11);
    EXPECT_NEAR(est.platform_separation_m, kGeometry.platform_separation_m, 1e-14);
  }
}

TEST(Estimator, HomePoseIsZenithWithAzimuthZero) {
  const double a0 = home_joint_angle_rad(kGeometry);
  PointingEstimate est;
  ASSERT_EQ(estimate_pointing(kGeometry, {a0, a0, a0}, est), KinStatus::kOk);
  EXPECT_NEAR(est.pointing.el_rad, kPi / 2, 1e-15);
  EXPECT_EQ(est.pointing.az_rad, 0.0);
}

TEST(Estimator, RejectsNonPhysicalInput) {
  PointingEstimate est;
  est.platform_separation_m = 42.0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(estimate_pointing(kGeometry, {0.1, nan, 0.1}, est), KinStatus::kInvalidInput);
  // Every middle joint at the upper frame origin: no mid-plane.
  MountGeometry folded = kGeometry;
  folded.hinge_radius_m = folded.link_length_m;  // then β = 0 puts every G_i at the origin
  EXPECT_EQ(estimate_pointing(folded, {0.0, 0.0, 0.0}, est), KinStatus::kDegenerate);
  // Middle joints far above the upper platform: the mid-plane would face away from the base.
  EXPECT_EQ(estimate_pointing(kGeometry, {-2.5, -2.5, -2.5}, est), KinStatus::kUnreachable);
  EXPECT_EQ(est.platform_separation_m, 42.0);
}

// Misprint 1: the printed matrix is right with R = the hinge triangle's side (√3 × radius).
// Misprint 2: its "El" is the zenith angle, 0 at home where the text says El = 90°.
TEST(PatentMisprints, PrintedMatrixNeedsTheTriangleSideAndGivesTheZenithAngle) {
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> az(0.0, kTwoPi), el(deg_to_rad(10.0), deg_to_rad(60.0));
  double worst_with_radius_deg = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const Pointing p{az(rng), el(rng)};
    JointAngles beta{};
    ASSERT_EQ(solve_ik(kGeometry, {}, p, beta), KinStatus::kOk);
    const double side_m = std::sqrt(3.0) * kGeometry.hinge_radius_m;
    const Pointing printed_side =
        patent_printed_angles(patent_printed_normal(kGeometry.link_length_m, side_m, beta));
    EXPECT_NEAR(printed_side.az_rad, p.az_rad, 1e-9);
    EXPECT_NEAR(printed_side.el_rad, kPi / 2 - p.el_rad, 1e-9);  // zenith angle, not elevation
    const Pointing printed_radius = patent_printed_angles(
        patent_printed_normal(kGeometry.link_length_m, kGeometry.hinge_radius_m, beta));
    const double error_deg = rad_to_deg(great_circle_rad(
        boresight_from_pointing({printed_radius.az_rad, kPi / 2 - printed_radius.el_rad}),
        boresight_from_pointing(p)));
    worst_with_radius_deg = std::max(worst_with_radius_deg, error_deg);
  }
  EXPECT_GT(worst_with_radius_deg, 10.0) << "R read as the radius should be off by tens of degrees";

  const double a0 = home_joint_angle_rad(kGeometry);
  const Pointing home = patent_printed_angles(patent_printed_normal(
      kGeometry.link_length_m, std::sqrt(3.0) * kGeometry.hinge_radius_m, {a0, a0, a0}));
  EXPECT_NEAR(home.el_rad, 0.0, 1e-15) << "printed El is 0 at the home pose (elevation 90°)";
}

// Misprint 3: §0045 prints q = K·H·cos(Az); the normal's z component is cos(El/2) (El the
// printed zenith angle), i.e. q/|(m,p,q)| = cos(γ/2).
TEST(PatentMisprints, QIsCosineOfHalfZenithAngleNotOfAzimuth) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> az(0.0, kTwoPi), el(deg_to_rad(10.0), kPi / 2);
  int disagree_with_cos_az = 0;
  for (int i = 0; i < 1000; ++i) {
    const Pointing p{az(rng), el(rng)};
    JointAngles beta{};
    ASSERT_EQ(solve_ik(kGeometry, {}, p, beta), KinStatus::kOk);
    const Vec3 mpq = patent_printed_normal(kGeometry.link_length_m,
                                           std::sqrt(3.0) * kGeometry.hinge_radius_m, beta);
    const double q_unit = mpq.z() / mpq.norm();
    const double zenith = kPi / 2 - p.el_rad;
    EXPECT_NEAR(q_unit, std::cos(zenith / 2), 1e-12);
    const double m_unit = mpq.x() / mpq.norm();
    EXPECT_NEAR(m_unit, std::sin(zenith / 2) * std::cos(p.az_rad), 1e-12);
    if (std::abs(q_unit - std::cos(p.az_rad)) > 0.05) ++disagree_with_cos_az;
  }
  EXPECT_GT(disagree_with_cos_az, 900);
}

}  // namespace
}  // namespace zenith::ctl
