// Workspace analysis of a mount geometry: the map of margins over azimuth and elevation, and the
// design scan that chose the default geometry (docs/geometry.md). Built on the controller's
// kinematics; the plant's general solver cross-checks it in tools/crosscheck.
#pragma once

#include <vector>

#include "controller/kinematics/inverse_kinematics.hpp"

namespace zenith::tools {

/// One pose of the map.
struct WorkspacePoint {
  double az_deg = 0.0;
  double el_deg = 0.0;
  ctl::KinStatus status = ctl::KinStatus::kOk;  ///< solve_ik with the given limits
  bool reachable = false;                       ///< every leg closes (limits aside)
  ctl::WorkspaceMargins margins;                ///< valid when reachable
  double hinge_clearance_m = 0.0;  ///< min |P_i − Q_i|: lower to upper hinge of the same leg
  double encoder_gain = 0.0;       ///< σ_max of ∂(pointing error)/∂β, rad per rad
};

/// Margins of every pose on a grid az ∈ [0, 360) step az_step, el ∈ [el_min, 90] step el_step.
std::vector<WorkspacePoint> map_workspace(const ctl::MountGeometry& g,
                                          const ctl::WorkspaceLimits& limits, double az_step_deg,
                                          double el_min_deg, double el_step_deg);

/// Worst case over a required workspace (el ≥ el_min_deg at every azimuth).
struct WorkspaceSummary {
  bool all_reachable = false;
  double min_leg_transmission = 0.0;
  double min_middle_radius_m = 0.0;
  double max_condition = 0.0;
  double min_forward_rcond = 0.0;
  double min_hinge_clearance_m = 0.0;
  double max_encoder_gain = 0.0;
  /// The design score: the smallest of the normalised margins (transmission, radius / L,
  /// 5 / condition and 10 × forward rcond). 0 when any pose is unreachable.
  double score = 0.0;
};

WorkspaceSummary summarise(const ctl::MountGeometry& g, const std::vector<WorkspacePoint>& map);

/// One candidate of the design scan.
struct DesignCandidate {
  ctl::MountGeometry geometry;
  WorkspaceSummary summary;
};

/// Scans R/L ∈ [r_min, r_max] and H/2L ∈ [h_min, h_max] at link length L over the required
/// workspace (el ≥ el_min_deg), using the 60° symmetry of the mount, best score first.
std::vector<DesignCandidate> scan_designs(double link_length_m, double r_min, double r_max,
                                          double r_step, double h_min, double h_max, double h_step,
                                          double el_min_deg);

}  // namespace zenith::tools
