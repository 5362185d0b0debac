#include "controller/kinematics/inverse_kinematics.hpp"

#include "controller/kinematics/forward_conditioning.hpp"
#include "controller/kinematics/leg_geometry.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

namespace zenith::ctl {
using leg::kHingeDirections;
using leg::middle_joint;
using leg::middle_joint_velocity;

namespace {

bool finite(const Vec3& v) noexcept { return v.allFinite(); }

}  // namespace

std::string_view to_string(KinStatus status) noexcept {
  switch (status) {
    case KinStatus::kOk:
      return "ok";
    case KinStatus::kInvalidInput:
      return "invalid input";
    case KinStatus::kBelowElevationLimit:
      return "below the elevation limit";
    case KinStatus::kUnreachable:
      return "unreachable";
    case KinStatus::kIllConditioned:
      return "ill-conditioned (inside the singularity margin)";
    case KinStatus::kDegenerate:
      return "degenerate (middle joints collinear)";
  }
  return "unknown";
}

double home_joint_angle_rad(const MountGeometry& g) noexcept {
  return std::asin(g.platform_separation_m / (2.0 * g.link_length_m));
}

double WorkspaceMargins::min_leg_transmission() const noexcept {
  return *std::min_element(leg_transmission.begin(), leg_transmission.end());
}

double WorkspaceMargins::min_middle_radius_m() const noexcept {
  return *std::min_element(middle_radius_m.begin(), middle_radius_m.end());
}

KinStatus ik_from_normal(const MountGeometry& g, const Vec3& n, JointAngles& alpha_rad) noexcept {
  if (!finite(n) || std::abs(n.squaredNorm() - 1.0) > 1e-9 || n.z() <= 0.0) {
    return KinStatus::kInvalidInput;
  }
  const double L = g.link_length_m;
  JointAngles result{};
  for (int leg = 0; leg < 3; ++leg) {
    const double s = n.dot(kHingeDirections[leg]);
    const double a = -L * s;
    const double b = L * n.z();
    const double d = 0.5 * g.platform_separation_m - g.hinge_radius_m * s;
    const double rho = std::hypot(a, b);
    const double ratio = d / rho;
    if (!(std::abs(ratio) <= 1.0)) return KinStatus::kUnreachable;
    result[leg] = std::atan2(b, a) - std::acos(ratio);
  }
  alpha_rad = result;
  return KinStatus::kOk;
}

Eigen::Matrix<double, 3, 2> ik_jacobian(const MountGeometry& g, const Vec3& n,
                                        const JointAngles& alpha_rad) noexcept {
  // f_i = n·G_i(α_i) − H/2 = 0 with n = (z + b)/|z + b| and db = T de gives
  // ∂α_i/∂e = −(G_i − c)ᵀ T / (|z + b| · L · n·v_i), c = (H/2) n the mid-plane centre.
  const Vec3 b = boresight_from_mid_plane_normal(n);
  const Eigen::Matrix<double, 3, 2> t = tangent_basis(b);
  const double norm_z_plus_b = (b + Vec3::UnitZ()).norm();
  const Vec3 centre = 0.5 * g.platform_separation_m * n;
  Eigen::Matrix<double, 3, 2> j;
  for (int leg = 0; leg < 3; ++leg) {
    const Vec3 in_plane = middle_joint(g, leg, alpha_rad[leg]) - centre;
    const double n_dot_v = n.dot(middle_joint_velocity(leg, alpha_rad[leg]));
    j.row(leg) = -(in_plane.transpose() * t) / (norm_z_plus_b * g.link_length_m * n_dot_v);
  }
  return j;
}

WorkspaceMargins workspace_margins(const MountGeometry& g, const Vec3& n,
                                   const JointAngles& alpha_rad) noexcept {
  WorkspaceMargins m;
  const Vec3 centre = 0.5 * g.platform_separation_m * n;
  Eigen::Matrix3d j;
  bool singular = false;
  for (int leg = 0; leg < 3; ++leg) {
    const double n_dot_v = n.dot(middle_joint_velocity(leg, alpha_rad[leg]));
    m.leg_transmission[leg] = std::abs(n_dot_v);
    // G_i lies in the mid-plane, so its distance from the axis is |G_i − c|.
    m.middle_radius_m[leg] = (middle_joint(g, leg, alpha_rad[leg]) - centre).norm();
    if (n_dot_v == 0.0) singular = true;
    // ∂α_i/∂(H/L) = 1 / (2 n·v_i).
    j(leg, 2) = singular ? 0.0 : 1.0 / (2.0 * n_dot_v);
  }
  m.forward_rcond = forward_rcond(g, n, alpha_rad);
  if (singular) {
    m.condition = std::numeric_limits<double>::infinity();
    return m;
  }
  j.leftCols<2>() = ik_jacobian(g, n, alpha_rad);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(j.transpose() * j, Eigen::EigenvaluesOnly);
  const double lo = eig.eigenvalues()(0), hi = eig.eigenvalues()(2);
  m.condition = lo > 0.0 ? std::sqrt(hi / lo) : std::numeric_limits<double>::infinity();
  return m;
}

KinStatus solve_ik(const MountGeometry& g, const WorkspaceLimits& limits, const Pointing& pointing,
                   JointAngles& alpha_rad, WorkspaceMargins* margins) noexcept {
  if (!std::isfinite(pointing.az_rad) || !std::isfinite(pointing.el_rad) ||
      pointing.el_rad > 0.5 * kPi + 1e-12) {
    return KinStatus::kInvalidInput;
  }
  if (pointing.el_rad < limits.min_elevation_rad) return KinStatus::kBelowElevationLimit;
  const Vec3 n = mid_plane_normal_from_boresight(boresight_from_pointing(pointing));
  JointAngles alpha{};
  const KinStatus status = ik_from_normal(g, n, alpha);
  if (status != KinStatus::kOk) return status;
  const WorkspaceMargins m = workspace_margins(g, n, alpha);
  if (margins != nullptr) *margins = m;
  if (m.min_leg_transmission() < limits.min_leg_transmission ||
      m.min_middle_radius_m() < limits.min_middle_radius_m ||
      !(m.condition <= limits.max_condition) || !(m.forward_rcond >= limits.min_forward_rcond)) {
    return KinStatus::kIllConditioned;
  }
  alpha_rad = alpha;
  return KinStatus::kOk;
}

}  // namespace zenith::ctl
