// Conditioning of the full mechanism at a symmetric pose: the forward singularities that the
// constant-H model cannot see.
//
// With the three α locked, the upper platform has six pose unknowns and each leg imposes two
// constraints: its upper link has length L, and it lies in the plane normal to the upper
// revolute axis. At a pose where the 6×6 Jacobian of these constraints with respect to the
// platform twist loses rank, the platform can move with the drives locked: the symmetric
// assembly meets an asymmetric one (DESIGN.md §2), and the patent's estimator, which assumes
// symmetry, can no longer be trusted. The symmetric model (IK, margins in workspace_limits.hpp)
// is blind to these; this file is the controller's own check of them.
//
// Per leg i, with Q_i the upper hinge, T_i its axis, d_i = Q_i − G_i, all in the mount frame and
// the twist (δp, δφ) applied about the platform origin C:
//   length row: [d_iᵀ/L,  ((Q_i − C) × d_i)ᵀ/L]
//   plane row:  [T_iᵀ,    ((Q_i − C) × T_i + T_i × d_i)ᵀ]
// The rotation columns are scaled by the hinge radius so that every column is in metres per
// metre, and the figure is σ_min/σ_max (1 well conditioned, 0 singular).
#pragma once

#include <Eigen/Core>

#include "controller/kinematics/boresight.hpp"
#include "controller/kinematics/mount_geometry.hpp"

namespace zenith::ctl {

using Mat6 = Eigen::Matrix<double, 6, 6>;

/// The 6×6 constraint Jacobian at the symmetric pose (n, α), rotation columns scaled by R.
/// Precondition: (n, α) from ik_from_normal.
Mat6 forward_constraint_jacobian(const MountGeometry& g, const Vec3& normal,
                                 const JointAngles& alpha_rad) noexcept;

/// σ_min/σ_max of forward_constraint_jacobian: the forward-conditioning margin.
double forward_rcond(const MountGeometry& g, const Vec3& normal,
                     const JointAngles& alpha_rad) noexcept;

}  // namespace zenith::ctl
