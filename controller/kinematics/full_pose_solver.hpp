// The upper platform's pose on the mount as built (full_geometry.hpp), by Newton's method on the
// legs' closure, from either side's joint angles:
//   from β (the upper encoders): the middle joints are known in the upper frame, and each must
//     lie on its lower link's circle: in the plane normal to a_i through P_i, at l_i from P_i;
//   from α (the drives): the middle joints are known in the base frame, and each must lie on its
//     upper link's circle (T_i, Q_i, m_i) in the upper frame.
// Six equations, six unknowns (the pose's rotation and position), per leg
//   plane:  n_i·(y_i − c_i) = 0,   sphere: (|y_i − c_i|² − r_i²) / 2r_i = 0,
// with y_i = R x_i + p. A twist (φ, δp) moves y_i by δp + φ × R x_i, so the Jacobian's rows are
//   [n_iᵀ, (R x_i × n_i)ᵀ] and [d_iᵀ/r_i, (R x_i × d_i)ᵀ/r_i],  d_i = y_i − c_i,
// solved with a fixed-size LU: no allocation, a few µs (controller/kinematics/README.md).
// Warm start: the last cycle's pose, or the patent's closed form (patent_pose).
#pragma once

#include <Eigen/Core>

#include "controller/kinematics/estimator.hpp"
#include "controller/kinematics/full_geometry.hpp"
#include "controller/kinematics/status.hpp"

namespace zenith::ctl {

/// Upper frame → base frame: a point X of the upper platform is at rotation·X + position_m.
struct PlatformPose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Vec3 position_m = Vec3::Zero();
};

struct PoseSolverSettings {
  int max_iterations = 8;
  /// Converged when the Newton step is below this, in metres and radians (1e-10 rad is 10⁻⁵ of
  /// a 16-bit encoder's count).
  double step_tolerance = 1e-10;
  /// What residual (m) a converged pose may keep: above it the angles fit no pose.
  double residual_tolerance_m = 1e-9;
};

struct PoseSolution {
  PlatformPose pose;
  int iterations = 0;
  double residual_m = 0.0;  ///< largest closure residual at the solution
};

/// The symmetric mechanism's pose of a closed-form estimate: the base reflected through its
/// mid-plane, R = (I − 2nnᵀ) diag(1, 1, −1), C = H n.
PlatformPose mirror_pose(const PointingEstimate& estimate) noexcept;

/// The patent's closed-form pose from β (zero offsets removed): the upper platform is the base
/// reflected through the mid-plane, R = (I − 2nnᵀ) diag(1, 1, −1), C = H n. kOk or the
/// estimator's status.
KinStatus patent_pose(const MountGeometry& nominal, const FullGeometry& geometry,
                      const JointAngles& beta_measured_rad, PlatformPose& pose) noexcept;

/// The pose from the upper encoders' readings, starting at `warm`. `solution` is written only on
/// kOk; kInvalidInput for non-finite input, kUnreachable when Newton does not close the legs,
/// kDegenerate when the Jacobian is singular.
KinStatus pose_from_beta(const FullGeometry& geometry, const JointAngles& beta_measured_rad,
                         const PlatformPose& warm, const PoseSolverSettings& settings,
                         PoseSolution& solution) noexcept;

/// The pose from the lower joint angles α (the drives' side), starting at `warm`.
KinStatus pose_from_alpha(const FullGeometry& geometry, const JointAngles& alpha_rad,
                          const PlatformPose& warm, const PoseSolverSettings& settings,
                          PoseSolution& solution) noexcept;

/// What the upper encoders read at a pose the mount takes at α: each middle joint, from the
/// lower link, taken to the upper frame (the inverse of pose_from_beta, for tests and tools).
JointAngles beta_readings(const FullGeometry& geometry, const JointAngles& alpha_rad,
                          const PlatformPose& pose) noexcept;

/// The RF boresight of a pose, base (mount) frame.
Vec3 rf_boresight(const FullGeometry& geometry, const PlatformPose& pose) noexcept;

}  // namespace zenith::ctl
