// The patent's pointing estimator (CN 112310645 B, claim 1 step 4), implemented geometrically.
//
// From the three upper encoder angles β_i, the middle joints in upper coordinates are
//   G_i = (R − L cos β_i) E_i − L sin β_i Z.
// The normal N = (G_2 − G_1) × (G_3 − G_1) of the mid-plane, in upper coordinates, is
// proportional to (−n_x, −n_y, n_z) for the mid-plane normal n in mount coordinates (the upper
// frame is the mirror image of the base frame, with Z flipped to keep it right-handed). Then
//   azimuth = atan2(n_y, n_x),  zenith angle γ = 2 atan2(√(n_x² + n_y²), n_z),  el = 90° − γ,
// and the distance of the plane from C gives the platform separation H = −2 n_u·G_1.
//
// The printed formula has three misprints (docs/kinematics.md): its R terms are right only for
// R = √3 × hinge-circle radius (the hinge triangle's side); its "El" is the zenith angle γ; and
// §0045's q = K·H·cos(Az) should read cos(γ/2). `patent_printed_normal` below is the printed
// matrix, kept so that tests can show each misprint against this implementation.
//
// The estimator assumes the ideal symmetric mechanism: drive-side errors vanish from it, while
// asymmetric geometry errors do not (docs/kinematics.md quantifies both).
#pragma once

#include "controller/kinematics/boresight.hpp"
#include "controller/kinematics/mount_geometry.hpp"
#include "controller/kinematics/status.hpp"

namespace zenith::ctl {

struct PointingEstimate {
  Pointing pointing;
  Vec3 boresight = Vec3::UnitZ();         ///< mount frame
  Vec3 mid_plane_normal = Vec3::UnitZ();  ///< n, mount frame
  double platform_separation_m = 0.0;     ///< H implied by β; constant in ideal motion
};

/// Estimates the pointing from β (rad). kInvalidInput for non-finite β; kDegenerate when the
/// middle joints are (nearly) collinear; kUnreachable when β comes from no physical pose (the
/// implied mid-plane faces away from the base, n·z ≤ 0, or lies above the upper platform, H ≤ 0).
/// `estimate` is written only on kOk.
KinStatus estimate_pointing(const MountGeometry& g, const JointAngles& beta_rad,
                            PointingEstimate& estimate) noexcept;

/// The patent's printed matrix: (m, p, q) = row1 × row2 with
///   row1 = (½L cos β2 + L cos β1 − (√3/2)R,  −(√3/2)L cos β2 + ½R,  L sin β2 − L sin β1)
///   row2 = (½L cos β3 + L cos β1 − (√3/2)R,   (√3/2)L cos β3 − ½R,  L sin β3 − L sin β1)
/// where `r_printed_m` is whatever is substituted for the patent's R.
Vec3 patent_printed_normal(double link_length_m, double r_printed_m,
                           const JointAngles& beta_rad) noexcept;

/// The patent's printed angles from (m, p, q): Az = atan2(p, m) in [0, 2π) and
/// "El" = 2·atan(√(m² + p²)/q), returned as {az, el} exactly as printed (no 90° − conversion).
Pointing patent_printed_angles(const Vec3& mpq) noexcept;

}  // namespace zenith::ctl
