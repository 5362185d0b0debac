// Linearisation of the solved mechanism and the virtual-work map (see the header).
#include "plant/physics/mechanism_statics.hpp"

#include <Eigen/LU>

namespace zenith::plant {

MechanismLinearisation linearise(const MechanismGeometry& geometry, const JointAngles& alpha_rad,
                                 const PlatformPose& pose, const JointAngles& beta_rad) noexcept {
  MechanismLinearisation out;
  const LoopClosure lc = evaluate_loop_closure(geometry, alpha_rad, pose);
  out.lu.compute(lc.jacobian);
  out.leg_directions = lc.jacobian.leftCols<3>();
  out.pose_rate = -out.lu.solve(lc.d_residual_dalpha);
  if (!out.pose_rate.allFinite()) {
    out.pose_rate.setZero();
    return out;
  }
  const Eigen::Matrix3d rt = pose.rotation.transpose();
  for (int i = 0; i < kNumLegs; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double alpha = alpha_rad[k];
    const double beta = beta_rad[k];
    const Eigen::Vector3d r = geometry.lower_middle_joint_m(i, alpha) - pose.position_m;
    // Middle joint relative to the upper hinge along U_i, W_i: (m cos beta, m sin beta).
    const double m = geometry.leg(i).upper_link_m;
    const double x = m * std::cos(beta);
    const double y = m * std::sin(beta);
    const Eigen::Vector3d c =
        (x * geometry.upper_positive_dir(i) - y * geometry.upper_zero_dir(i)) / (x * x + y * y);
    const Eigen::Vector3d g_rate = geometry.lower_middle_joint_rate_m(i, alpha);
    for (int j = 0; j < kNumLegs; ++j) {
      const Eigen::Vector3d dp = out.pose_rate.block<3, 1>(0, j);
      const Eigen::Vector3d dphi = out.pose_rate.block<3, 1>(3, j);
      Eigen::Vector3d dg = -dp - dphi.cross(r);
      if (i == j) dg += g_rate;
      out.beta_rate(i, j) = c.dot(rt * dg);
    }
  }
  out.valid = out.beta_rate.allFinite();
  return out;
}

std::array<Eigen::Vector3d, kNumLegs> middle_joint_forces_N(
    const MechanismLinearisation& linearisation, const Eigen::Vector3d& force_N,
    const Eigen::Vector3d& moment_about_c_Nm) noexcept {
  std::array<Eigen::Vector3d, kNumLegs> out = zero_vectors();
  if (!linearisation.valid) return out;
  Vector6d wrench;
  wrench << force_N, moment_about_c_Nm;
  Vector6d lambda = linearisation.lu.transpose().solve(wrench);  // J^T lambda = -W
  lambda = -lambda;
  if (!lambda.allFinite()) return out;
  const Matrix63d& dirs = linearisation.leg_directions;
  for (int i = 0; i < kNumLegs; ++i) {
    out[static_cast<std::size_t>(i)] = lambda[2 * i] * dirs.row(2 * i).transpose() +
                                       lambda[2 * i + 1] * dirs.row(2 * i + 1).transpose();
  }
  return out;
}

Eigen::Vector3d joint_torques_Nm(const Matrix63d& pose_rate, const Eigen::Vector3d& force_N,
                                 const Eigen::Vector3d& moment_about_c_Nm) noexcept {
  return pose_rate.topRows<3>().transpose() * force_N +
         pose_rate.bottomRows<3>().transpose() * moment_about_c_Nm;
}

}  // namespace zenith::plant
