// Statics and first-order kinematics of the mechanism at a solved pose, from the loop-closure
// Jacobian of the forward solver (plant/kinematics/forward_solver.hpp).
//
// With the residuals f(x, alpha) = 0, x = [dp; dphi] (translation of C, rotation about C, both
// base frame, left-multiplicative), the pose moves with the drives as
//   S = dx/dalpha = -J^-1 (df/dalpha)                                  (6 x 3)
// A wrench on the upper platform, force F (base frame) and moment M about C (base frame), does
// the virtual work F.dp + M.dphi = (S^T [F; M]) . dalpha, so the torque it puts on the lower
// joints (positive along +alpha) is
//   tau = S^T [F; M]
// which for gravity is tau = -dU/dalpha (U the potential energy): the test checks it against a
// finite difference of U through the solver. The payload's reflected inertia is S^T M6 S with M6
// its spatial inertia about C.
//
// The upper joint angles move as dbeta_i = c_i . R^T (G_i' dalpha_i - dp - dphi x (G_i - p)) with
// c_i = (x W_i - y U_i) / (x^2 + y^2), (x, y) the middle joint's coordinates along the zero and
// positive directions (U_i, W_i) of beta_i: the derivative of beta_i = atan2(y, x).
//
// The same constraints carry the forces through the middle joints. Constraint k's reaction on the
// platform is lambda_k df_k/dx, so equilibrium with the external wrench W = [F; M] is
// J^T lambda = -W, and leg i pushes on the platform, through its middle joint, with
//   F_i = lambda_2i d_i / m_i + lambda_2i+1 t_i
// applied at G_i: along the upper link and along the upper hinge's axis, never across the link in
// its plane (the upper hinge is free about t_i). F_i is the force the lower link puts on the upper
// one.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <array>

#include "plant/kinematics/forward_solver.hpp"
#include "plant/kinematics/mechanism_geometry.hpp"

namespace zenith::plant {

struct MechanismLinearisation {
  Matrix63d pose_rate = Matrix63d::Zero();  ///< S = d[p; phi]/dalpha, m/rad, rad/rad
  Eigen::Matrix3d beta_rate = Eigen::Matrix3d::Identity();  ///< dbeta/dalpha
  Eigen::PartialPivLU<Matrix6d> lu;                         ///< of the loop-closure Jacobian J
  Matrix63d leg_directions = Matrix63d::Zero();  ///< rows 2i, 2i+1: d_i^T / m_i, t_i^T (J's left)
  bool valid = false;                            ///< false when J is singular to working precision
};

/// Force through each middle joint (lower link on upper link, base frame, N) that balances a
/// force through C and a moment about C on the platform (base frame). Zero when not valid.
std::array<Eigen::Vector3d, kNumLegs> middle_joint_forces_N(
    const MechanismLinearisation& linearisation, const Eigen::Vector3d& force_N,
    const Eigen::Vector3d& moment_about_c_Nm) noexcept;

/// Linearisation at a solved (alpha, pose, beta). Never throws, never allocates.
MechanismLinearisation linearise(const MechanismGeometry& geometry, const JointAngles& alpha_rad,
                                 const PlatformPose& pose, const JointAngles& beta_rad) noexcept;

/// tau = S^T [F; M]: joint torques of a force (through C) and a moment about C, base frame, N m.
Eigen::Vector3d joint_torques_Nm(const Matrix63d& pose_rate, const Eigen::Vector3d& force_N,
                                 const Eigen::Vector3d& moment_about_c_Nm) noexcept;

/// The wrench about C of a force applied at a point of the platform (offset from C, base frame).
inline Eigen::Vector3d moment_about_c_Nm(const Eigen::Vector3d& offset_from_c_m,
                                         const Eigen::Vector3d& force_N) noexcept {
  return offset_from_c_m.cross(force_N);
}

}  // namespace zenith::plant
