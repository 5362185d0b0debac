#include "controller/kinematics/forward_conditioning.hpp"

#include "controller/kinematics/leg_geometry.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace zenith::ctl {

Mat6 forward_constraint_jacobian(const MountGeometry& g, const Vec3& n,
                                 const JointAngles& alpha_rad) noexcept {
  const double R = g.hinge_radius_m, L = g.link_length_m, half_h = 0.5 * g.platform_separation_m;
  const Vec3 centre_upper = g.platform_separation_m * n;  // C = H n
  Mat6 j;
  for (int i = 0; i < 3; ++i) {
    const Vec3 tangent = leg::hinge_axis(i);
    const Vec3 lower_hinge = R * leg::kHingeDirections[i];
    const Vec3 middle = leg::middle_joint(g, i, alpha_rad[i]);
    // The upper hinge and axis are the mirror images of the lower ones in the mid-plane.
    const Vec3 upper_hinge = lower_hinge - 2.0 * (n.dot(lower_hinge) - half_h) * n;
    const Vec3 upper_axis = tangent - 2.0 * n.dot(tangent) * n;
    const Vec3 d = upper_hinge - middle;
    const Vec3 arm = upper_hinge - centre_upper;
    j.block<1, 3>(2 * i, 0) = d.transpose() / L;
    // Rotation columns divided by R: δφ·R is a displacement in metres.
    j.block<1, 3>(2 * i, 3) = arm.cross(d).transpose() / (L * R);
    j.block<1, 3>(2 * i + 1, 0) = upper_axis.transpose();
    j.block<1, 3>(2 * i + 1, 3) = (arm.cross(upper_axis) + upper_axis.cross(d)).transpose() / R;
  }
  return j;
}

double forward_rcond(const MountGeometry& g, const Vec3& n, const JointAngles& alpha_rad) noexcept {
  const Mat6 j = forward_constraint_jacobian(g, n, alpha_rad);
  Eigen::SelfAdjointEigenSolver<Mat6> eig(j.transpose() * j, Eigen::EigenvaluesOnly);
  const double lo = std::max(eig.eigenvalues()(0), 0.0), hi = eig.eigenvalues()(5);
  return hi > 0.0 ? std::sqrt(lo / hi) : 0.0;
}

}  // namespace zenith::ctl
