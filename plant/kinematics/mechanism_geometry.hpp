// Geometry model of the real (erroneous) 3RSR mechanism used by the plant emulator: where every
// hinge sits, which way every revolute axis points, how long every link is, and how the RF
// boresight sits on the upper platform. The forward solver and the boresight computation read it;
// the controller never does (it has its own, independent, nominal kinematics).
//
// Frames (DESIGN.md §2). Base O-xyz: origin at the centre of the lower hinge circle, x towards
// lower hinge 1, z up. Upper C-XYZ: origin at the centre of the upper hinge circle, X towards
// upper hinge 1, Z along the (mechanical) boresight. Leg i = 0, 1, 2 sits at theta_i = 0°, 120°,
// 240°; e_i = (cos theta_i, sin theta_i, 0) in the base frame and E_i, the same numbers, in the
// upper frame.
//
// Per leg the model holds: lower hinge point P_i and unit axis a_i (base frame), lower link length
// l_i; upper hinge point Q_i and unit axis T_i (upper frame), upper link length m_i.
//
// Joint-angle zero directions, defined so that a tilted axis still gives a well-defined angle:
//   lower: u_i = normalise(-e_i - (-e_i . a_i) a_i),  w_i = a_i x u_i,
//          G_i = P_i + l_i (cos(alpha_i) u_i + sin(alpha_i) w_i)          (base frame)
//   upper: U_i = normalise(-E_i - (-E_i . T_i) T_i),  W_i = U_i x T_i,
//          G_i = Q_i + m_i (cos(beta_i) U_i + sin(beta_i) W_i)            (upper frame)
// With the nominal axes a_i = z x e_i and T_i = Z x E_i this gives u_i = -e_i, w_i = z,
// U_i = -E_i, W_i = -Z, i.e. exactly the patent's
//   G_i = R e_i + L(-cos(alpha_i) e_i + sin(alpha_i) z)   (base frame),
//   G_i = R E_i + L(-cos(beta_i) E_i - sin(beta_i) Z)     (upper frame).
// The upper construction is the mirror image of the lower one (a reflection reverses the cross
// product, hence W = U x T against w = a x u), so a mirror-symmetric mechanism has
// beta_i = alpha_i.
//
// Errors (GeometryErrors), all deltas from nominal (hinge radius R, link length L):
//   P_i = (R + dR_lower) e_i + lower_hinge_offset_m            (base frame)
//   Q_i = (R + dR_upper) E_i + upper_hinge_offset_m            (upper frame)
//   a_i = Rot(e_i, tilt[0]) Rot(z, tilt[1]) (z x e_i)          (lower_axis_tilt_rad)
//   T_i = Rot(E_i, tilt[0]) Rot(Z, tilt[1]) (Z x E_i)          (upper_axis_tilt_rad)
//   l_i = L + lower_link_error_m,  m_i = L + upper_link_error_m
// where Rot(k, angle) is the right-handed rotation about the unit vector k. tilt[0] about the
// radial direction tips the axis out of the platform plane (positive lifts its +tangent end towards
// +z or +Z); tilt[1] about the platform normal turns it within the plane. Mirror-symmetric errors
// (which keep beta = alpha) are therefore: equal link errors and radius errors, hinge offsets
// (dx, dy, dz) below against (dx, dy, -dz) above, and tilts (a, b) below against (-a, b) above.
//
// Reflector boresight offset (boresight_offset_rad = [ox, oy]): the RF boresight in the upper frame
// is b = Rot(X, ox) Rot(Y, oy) Z = (sin oy, -sin ox cos oy, cos ox cos oy).
//
// Two things change after construction, both noexcept and allocation-free:
//   - the middle joints' link-end offsets o_i (set_link_end_offsets): where the upper link's joint
//     centre sits relative to the rigid lower link's end, in the lower link's own frame
//     [along the link, across it towards +alpha, along its axis]:
//       G_i = P_i + (l_i + o_r) e_r + o_n e_n + o_a a_i,  e_r = cos a u_i + sin a w_i,
//       e_n = -sin a u_i + cos a w_i
//     the plant sets them from the load (joint clearance, link compliance: mount_deflection.hpp);
//     lower_joint_angle_rad() stays the angle of the rigid link;
//   - thermal expansion (thermally_expanded): per leg, the hinge points scaled about their
//     platform's centre (P_i about O, Q_i about C) and the links scaled, axes unchanged.
#pragma once

#include <Eigen/Core>
#include <array>

#include "plant/kinematics/nominal_geometry.hpp"

namespace zenith::plant {

inline constexpr int kNumLegs = 3;

/// Per-leg deviations from the nominal geometry.
struct LegErrors {
  Eigen::Vector3d lower_hinge_offset_m = Eigen::Vector3d::Zero();  ///< base frame
  Eigen::Vector3d upper_hinge_offset_m = Eigen::Vector3d::Zero();  ///< upper frame
  Eigen::Vector2d lower_axis_tilt_rad = Eigen::Vector2d::Zero();   ///< [about e_i, about z]
  Eigen::Vector2d upper_axis_tilt_rad = Eigen::Vector2d::Zero();   ///< [about E_i, about Z]
  double lower_link_error_m = 0.0;
  double upper_link_error_m = 0.0;
};

/// Deviations from the nominal geometry, as read from a geometry file.
struct GeometryErrors {
  std::array<LegErrors, kNumLegs> legs{};
  double lower_hinge_radius_error_m = 0.0;  ///< added to R for all lower hinges
  double upper_hinge_radius_error_m = 0.0;  ///< added to R for all upper hinges
  Eigen::Vector2d boresight_offset_rad = Eigen::Vector2d::Zero();  ///< [about X, about Y]
};

/// Actual geometry of one leg.
struct LegGeometry {
  Eigen::Vector3d lower_hinge_m;  ///< P_i, base frame
  Eigen::Vector3d lower_axis;     ///< a_i, unit, base frame
  double lower_link_m;            ///< l_i
  Eigen::Vector3d upper_hinge_m;  ///< Q_i, upper frame
  Eigen::Vector3d upper_axis;     ///< T_i, unit, upper frame
  double upper_link_m;            ///< m_i
};

/// Load-dependent offsets of the middle joints, one per leg, lower-link frame, m.
using LinkEndOffsets = std::array<Eigen::Vector3d, kNumLegs>;

/// Three zero vectors (Eigen's default constructor leaves them undefined).
inline std::array<Eigen::Vector3d, kNumLegs> zero_vectors() noexcept {
  return {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
}

/// Geometry of the real mechanism. Construction validates and may throw std::invalid_argument;
/// every query and the two updates (link-end offsets, thermal expansion) are noexcept and
/// allocation-free.
class MechanismGeometry {
 public:
  /// Nominal geometry with the default dimensions of nominal_geometry.hpp.
  MechanismGeometry();

  /// Nominal geometry: hinge circle radius R and link length L for all six links.
  static MechanismGeometry nominal(double hinge_radius_m = nominal::kHingeRadius_m,
                                   double link_length_m = nominal::kLinkLength_m);

  /// Nominal (R, L) plus the given errors (see the header comment for their meaning).
  static MechanismGeometry with_errors(const GeometryErrors& errors,
                                       double hinge_radius_m = nominal::kHingeRadius_m,
                                       double link_length_m = nominal::kLinkLength_m);

  /// Fully explicit geometry (e.g. a calibration result). Axes are normalised here. The nominal
  /// (R, L) are kept for scaling and home-pose purposes only.
  MechanismGeometry(const std::array<LegGeometry, kNumLegs>& legs,
                    const Eigen::Vector2d& boresight_offset_rad, double nominal_hinge_radius_m,
                    double nominal_link_length_m);

  const LegGeometry& leg(int i) const noexcept { return legs_[static_cast<std::size_t>(i)]; }

  /// Zero direction u_i and positive direction w_i of alpha_i (base frame, unit).
  const Eigen::Vector3d& lower_zero_dir(int i) const noexcept { return frame(i).lower_u; }
  const Eigen::Vector3d& lower_positive_dir(int i) const noexcept { return frame(i).lower_w; }
  /// Zero direction U_i and positive direction W_i of beta_i (upper frame, unit).
  const Eigen::Vector3d& upper_zero_dir(int i) const noexcept { return frame(i).upper_u; }
  const Eigen::Vector3d& upper_positive_dir(int i) const noexcept { return frame(i).upper_w; }

  /// Middle joint G_i from the lower link at alpha_i, base frame, m.
  Eigen::Vector3d lower_middle_joint_m(int i, double alpha_rad) const noexcept;
  /// d G_i / d alpha_i, base frame, m/rad.
  Eigen::Vector3d lower_middle_joint_rate_m(int i, double alpha_rad) const noexcept;
  /// Middle joint G_i from the upper link at beta_i, upper frame, m.
  Eigen::Vector3d upper_middle_joint_m(int i, double beta_rad) const noexcept;
  /// alpha_i of a point (base frame), from its projection on the lower link plane, in (-pi, pi].
  double lower_joint_angle_rad(int i, const Eigen::Vector3d& point_base_m) const noexcept;
  /// beta_i of a point (upper frame), from its projection on the upper link plane, in (-pi, pi].
  double upper_joint_angle_rad(int i, const Eigen::Vector3d& point_upper_m) const noexcept;

  /// A lower-link-frame vector [along, across, axial] at alpha_i, in the base frame.
  Eigen::Vector3d lower_link_frame_to_base(int i, double alpha_rad,
                                           const Eigen::Vector3d& v_link) const noexcept;
  /// A base-frame vector in leg i's lower-link frame at alpha_i.
  Eigen::Vector3d base_to_lower_link_frame(int i, double alpha_rad,
                                           const Eigen::Vector3d& v_base) const noexcept;

  /// The middle joints' offsets from the rigid lower links' ends (see the header comment).
  const LinkEndOffsets& link_end_offsets() const noexcept { return link_end_offsets_; }
  void set_link_end_offsets(const LinkEndOffsets& offsets_m) noexcept {
    link_end_offsets_ = offsets_m;
  }

  /// This geometry expanded per leg: hinge points and hinge radii by platform_factor (P_i about O,
  /// Q_i about C), both links by link_factor. Axes, offsets and the boresight are kept. Factors
  /// are 1 + expansion coefficient x temperature rise (positive; not checked).
  MechanismGeometry thermally_expanded(
      const std::array<double, kNumLegs>& link_factor,
      const std::array<double, kNumLegs>& platform_factor) const noexcept;

  /// RF boresight, unit vector in the upper frame (Z rotated by the reflector offset).
  const Eigen::Vector3d& boresight_upper() const noexcept { return boresight_upper_; }
  const Eigen::Vector2d& boresight_offset_rad() const noexcept { return boresight_offset_rad_; }

  double nominal_hinge_radius_m() const noexcept { return nominal_hinge_radius_m_; }
  double nominal_link_length_m() const noexcept { return nominal_link_length_m_; }

 private:
  struct LegFrame {
    Eigen::Vector3d lower_u, lower_w, upper_u, upper_w;
  };
  const LegFrame& frame(int i) const noexcept { return frames_[static_cast<std::size_t>(i)]; }

  std::array<LegGeometry, kNumLegs> legs_;
  std::array<LegFrame, kNumLegs> frames_;
  LinkEndOffsets link_end_offsets_ = zero_vectors();
  Eigen::Vector2d boresight_offset_rad_;
  Eigen::Vector3d boresight_upper_;
  double nominal_hinge_radius_m_;
  double nominal_link_length_m_;
};

/// Radial unit vector e_i of leg i (also E_i in upper coordinates).
Eigen::Vector3d radial_dir(int i) noexcept;

}  // namespace zenith::plant
