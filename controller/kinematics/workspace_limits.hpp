// Workspace limits with a conditioning margin. The mount has singularities near the edge of its
// workspace: a leg straightening (its lower and upper links in line), the middle joints closing
// onto the central axis (they become collinear: no mid-plane), and the full map from pose to joint
// angles losing rank. The limits keep every commanded pose a margin away from all of them.
#pragma once

#include <array>

#include "controller/kinematics/conventions.hpp"

namespace zenith::ctl {

/// Margins of one symmetric pose. Definitions (n the mid-plane normal, v_i the unit velocity of
/// middle joint i when α_i grows, c = (H/2)n the centre of the mid-plane):
///   leg_transmission[i] = |n·v_i| ∈ [0, 1]; 0 when leg i is straight (inverse singularity);
///   middle_radius_m[i]  = distance of G_i from the central axis through O and C (in the
///                         mid-plane); 0 when a middle joint reaches the axis, where the middle
///                         joints close up and become collinear (forward singularity);
///   condition           = condition number σ_max/σ_min of ∂α/∂(e_x, e_y, H/L), e the tangent
///                         pointing displacement; ∞ at either kind of singularity;
///   forward_rcond       = σ_min/σ_max of the full mechanism's 6×6 constraint Jacobian
///                         (forward_conditioning.hpp); 0 where the symmetric assembly meets an
///                         asymmetric one, which the constant-H model cannot see.
struct WorkspaceMargins {
  std::array<double, 3> leg_transmission{};
  std::array<double, 3> middle_radius_m{};
  double condition = 0.0;
  double forward_rcond = 0.0;

  double min_leg_transmission() const noexcept;
  double min_middle_radius_m() const noexcept;
};

/// Limits applied to every commanded pose. Defaults hold for the default geometry with a margin
/// (docs/geometry.md); a geometry of its own needs limits of its own.
struct WorkspaceLimits {
  double min_elevation_rad = deg_to_rad(10.0);
  double min_leg_transmission = 0.25;
  double min_middle_radius_m = 0.050;
  double max_condition = 12.0;
  double min_forward_rcond = 0.009;
};

}  // namespace zenith::ctl
