#include "controller/kinematics/forward_conditioning.hpp"

#include <gtest/gtest.h>

#include <random>

#include "controller/kinematics/inverse_kinematics.hpp"

namespace zenith::ctl {
namespace {

// The loop-closure constraints written out from scratch for the test: leg i's upper link length
// and its perpendicularity to the upper axis, as functions of the platform pose (R_up, C).
Eigen::Matrix<double, 6, 1> constraints(const MountGeometry& g, const JointAngles& alpha,
                                        const Eigen::Matrix3d& rot, const Vec3& c) {
  Eigen::Matrix<double, 6, 1> f;
  for (int i = 0; i < 3; ++i) {
    const double th = deg_to_rad(120.0 * i);
    const Vec3 e(std::cos(th), std::sin(th), 0.0), t(-std::sin(th), std::cos(th), 0.0);
    const Vec3 mid = g.hinge_radius_m * e + g.link_length_m * (-std::cos(alpha[i]) * e +
                                                               std::sin(alpha[i]) * Vec3::UnitZ());
    const Vec3 q = c + rot * (g.hinge_radius_m * e);
    f(2 * i) = (q - mid).squaredNorm() / (2.0 * g.link_length_m) - 0.5 * g.link_length_m;
    f(2 * i + 1) = (q - mid).dot(rot * t);
  }
  return f;
}

Eigen::Matrix3d symmetric_rotation(const Vec3& n) {
  const Eigen::Matrix3d mirror = Eigen::Matrix3d::Identity() - 2.0 * n * n.transpose();
  return mirror * Eigen::Vector3d(1.0, 1.0, -1.0).asDiagonal();
}

TEST(ForwardConditioning, JacobianMatchesFiniteDifferencesOfTheConstraints) {
  const MountGeometry& g = kDefaultMountGeometry;
  std::mt19937_64 rng(51);
  std::uniform_real_distribution<double> az(0.0, kTwoPi), el(deg_to_rad(10.0), kPi / 2);
  for (int k = 0; k < 200; ++k) {
    const Vec3 n = mid_plane_normal_from_boresight(boresight_from_pointing({az(rng), el(rng)}));
    JointAngles alpha{};
    ASSERT_EQ(ik_from_normal(g, n, alpha), KinStatus::kOk);
    const Eigen::Matrix3d rot = symmetric_rotation(n);
    const Vec3 c = g.platform_separation_m * n;
    // The symmetric pose closes every loop.
    EXPECT_LT(constraints(g, alpha, rot, c).norm(), 1e-14);
    const Mat6 j = forward_constraint_jacobian(g, n, alpha);
    const double h = 1e-7;
    for (int col = 0; col < 6; ++col) {
      Vec3 dp = Vec3::Zero(), dphi = Vec3::Zero();
      if (col < 3)
        dp[col] = h;
      else
        dphi[col - 3] = h / g.hinge_radius_m;  // scaled columns
      const Eigen::Matrix3d rot_plus =
          Eigen::AngleAxisd(dphi.norm(), dphi.normalized()).toRotationMatrix() * rot;
      const Eigen::Matrix3d rot_minus =
          Eigen::AngleAxisd(-dphi.norm(), dphi.normalized()).toRotationMatrix() * rot;
      const auto plus = constraints(g, alpha, col < 3 ? rot : rot_plus, c + dp);
      const auto minus = constraints(g, alpha, col < 3 ? rot : rot_minus, c - dp);
      const Eigen::Matrix<double, 6, 1> numeric = (plus - minus) / (2 * h);
      EXPECT_LT((j.col(col) - numeric).norm(), 1e-6) << "column " << col;
    }
  }
}

TEST(ForwardConditioning, DefaultGeometryIsFreeOfForwardSingularitiesInTheWorkspace) {
  const MountGeometry& g = kDefaultMountGeometry;
  double worst = 1.0;
  for (double el_deg = 10.0; el_deg <= 90.0; el_deg += 0.5) {
    for (double az_deg = 0.0; az_deg < 360.0; az_deg += 5.0) {
      const Vec3 n = mid_plane_normal_from_boresight(
          boresight_from_pointing({deg_to_rad(az_deg), deg_to_rad(el_deg)}));
      JointAngles alpha{};
      ASSERT_EQ(ik_from_normal(g, n, alpha), KinStatus::kOk);
      worst = std::min(worst, forward_rcond(g, n, alpha));
    }
  }
  EXPECT_GT(worst, WorkspaceLimits{}.min_forward_rcond);
}

// The flat design first considered (R 0.100, L 0.080, H 0.024 m, docs/geometry.md) passes its
// symmetric-model margins everywhere yet has a ring of forward singularities near el 75°: the
// check must find it.
TEST(ForwardConditioning, FindsTheSingularRingOfTheFlatDesign) {
  const MountGeometry flat{0.100, 0.080, 0.024};
  double worst = 1.0, worst_el = 0.0;
  for (double el_deg = 60.0; el_deg <= 90.0; el_deg += 0.05) {
    const Vec3 n =
        mid_plane_normal_from_boresight(boresight_from_pointing({0.0, deg_to_rad(el_deg)}));
    JointAngles alpha{};
    ASSERT_EQ(ik_from_normal(flat, n, alpha), KinStatus::kOk);
    const double rc = forward_rcond(flat, n, alpha);
    if (rc < worst) {
      worst = rc;
      worst_el = el_deg;
    }
  }
  EXPECT_LT(worst, 1e-4);
  EXPECT_NEAR(worst_el, 76.2, 0.5);
}

}  // namespace
}  // namespace zenith::ctl
