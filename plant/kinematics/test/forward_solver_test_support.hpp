// What the forward solver's tests share: the mount designs they solve, and comparisons of poses.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "plant/kinematics/forward_solver.hpp"
#include "plant/kinematics/nominal_geometry.hpp"
#include "plant/kinematics/test/kinematics_test_util.hpp"

namespace zenith::plant::test {

inline constexpr double kR = nominal::kHingeRadius_m;
inline constexpr double kL = nominal::kLinkLength_m;
inline constexpr double kH = nominal::kPlatformSeparation_m;

inline double rotation_angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a * b.transpose()).angle();
}

inline double max_beta_minus_alpha(const ForwardResult& r, const JointAngles& alpha) {
  double worst = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    worst = std::max(worst, std::abs(r.beta_rad[i] - alpha[i]));
  }
  return worst;
}

inline void expect_same_pose(const PlatformPose& a, const PlatformPose& b, double tol_rad,
                             double tol_m) {
  EXPECT_LE(rotation_angle(a.rotation, b.rotation), tol_rad);
  EXPECT_LE((a.position_m - b.position_m).norm(), tol_m);
}

// A mount design: nominal dimensions and the home separation.
struct Design {
  double r_m;
  double l_m;
  double h_m;
};
inline constexpr Design kDefault{kR, kL, kH};
// The project's first, flat design (docs/geometry.md, finding 1): kept here because its mirror
// branch has a forward-singular ring inside the workspace, which these tests need.
inline constexpr Design kFlat{0.100, 0.080, 0.024};

inline ForwardSolver make_solver(const Design& d, const GeometryErrors& errors = {}) {
  ForwardSolverConfig config;
  config.platform_separation_m = d.h_m;
  return ForwardSolver(MechanismGeometry::with_errors(errors, d.r_m, d.l_m), config);
}

// Joint angles along the ideal (H constant) path at azimuth az and the given zenith angle.
inline JointAngles ideal(const Design& d, double zenith_deg, double azimuth_deg) {
  return ideal_ik(d.r_m, d.l_m, d.h_m, zenith_deg * kDeg, azimuth_deg * kDeg);
}

}  // namespace zenith::plant::test
