// Closed-form inverse kinematics of the ideal mount at constant platform separation H.
//
// For mid-plane normal n, each leg's middle joint G_i must lie in the plane n·G = H/2:
//   A_i cos α + B_i sin α = D_i,  A_i = −L(n·e_i), B_i = L(n·z), D_i = H/2 − R(n·e_i),
//   α_i = atan2(B_i, A_i) − acos(D_i / ρ_i),  ρ_i = √(A_i² + B_i²).
// The minus branch is the one that gives α = asin(H/2L) at zenith (the home pose) and it is
// continuous over the whole workspace (B_i > 0 for any elevation above the horizon).
// |D_i| > ρ_i means leg i cannot reach the plane.
#pragma once

#include <Eigen/Core>

#include "controller/kinematics/boresight.hpp"
#include "controller/kinematics/mount_geometry.hpp"
#include "controller/kinematics/status.hpp"
#include "controller/kinematics/workspace_limits.hpp"

namespace zenith::ctl {

/// Joint angles α (rad) of the symmetric pose with mid-plane normal n. Checks reachability only:
/// kInvalidInput for a non-finite or non-unit n or n·z ≤ 0, kUnreachable if a leg cannot close.
/// `alpha_rad` is written only on kOk.
KinStatus ik_from_normal(const MountGeometry& g, const Vec3& normal,
                         JointAngles& alpha_rad) noexcept;

/// Margins (see WorkspaceMargins) of the symmetric pose (n, α), α from ik_from_normal.
WorkspaceMargins workspace_margins(const MountGeometry& g, const Vec3& normal,
                                   const JointAngles& alpha_rad) noexcept;

/// Full IK with limits: kBelowElevationLimit, kUnreachable or kIllConditioned (any margin
/// violated) instead of a solution too close to the edge. `alpha_rad` is written only on kOk;
/// `margins`, when given, is filled whenever the pose is reachable.
KinStatus solve_ik(const MountGeometry& g, const WorkspaceLimits& limits, const Pointing& pointing,
                   JointAngles& alpha_rad, WorkspaceMargins* margins = nullptr) noexcept;

/// ∂α/∂e at constant H: joint-angle change per tangent pointing displacement e (rad/rad, in the
/// tangent basis at the boresight; see boresight.hpp). Used for velocity feedforward and to map
/// workspace corrections to joint space. Precondition: (n, α) from ik_from_normal.
Eigen::Matrix<double, 3, 2> ik_jacobian(const MountGeometry& g, const Vec3& normal,
                                        const JointAngles& alpha_rad) noexcept;

}  // namespace zenith::ctl
