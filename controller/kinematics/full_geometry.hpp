// The mount as built, for the controller: every hinge, axis and link of the three legs, the
// upper encoders' zero offsets and the reflector's boresight on the upper platform. The patent's
// estimator assumes the nominal, symmetric mechanism (mount_geometry.hpp); this model is what a
// calibration identifies, and full_pose_solver.hpp solves the platform's pose from it.
//
// Frames as in docs/kinematics.md. Base O-xyz: origin at the centre of the lower hinge circle,
// x towards lower hinge 1, z up. Upper C-XYZ: origin at the centre of the upper hinge circle,
// X towards upper hinge 1, Z along the mechanical boresight. e_i (base) and E_i (upper) are the
// hinge directions at 0°, 120°, 240° (leg_geometry.hpp).
//
// Per leg: lower hinge P_i and unit axis a_i (base frame), lower link l_i; upper hinge Q_i and
// unit axis T_i (upper frame), upper link m_i. The joint angles are measured from directions
// that stay defined when an axis is tilted:
//   lower: u_i = normalise(−e_i − (−e_i·a_i) a_i),  w_i = a_i × u_i,
//          G_i = P_i + l_i (cos α_i u_i + sin α_i w_i)          (base frame)
//   upper: U_i = normalise(−E_i − (−E_i·T_i) T_i),  W_i = U_i × T_i,
//          G_i = Q_i + m_i (cos β_i U_i + sin β_i W_i)          (upper frame)
// With the nominal axes a_i = z × e_i, T_i = Z × E_i these are the patent's
//   G_i = R e_i + L(−cos α_i e_i + sin α_i z),  G_i = R E_i + L(−cos β_i E_i − sin β_i Z).
// An upper encoder reads β_i + beta_zero_offset_rad[i]. The RF boresight in the upper frame is
//   b = Rot(X, ox) Rot(Y, oy) Z = (sin oy, −sin ox cos oy, cos ox cos oy).
#pragma once

#include <array>
#include <string>

#include "controller/kinematics/boresight.hpp"
#include "controller/kinematics/conventions.hpp"
#include "controller/kinematics/mount_geometry.hpp"

namespace zenith::ctl {

struct FullLeg {
  Vec3 lower_hinge_m = Vec3::Zero();  ///< P_i, base frame
  Vec3 lower_axis = Vec3::UnitY();    ///< a_i, base frame (normalised by FullGeometry)
  double lower_link_m = 0.3;          ///< l_i
  Vec3 upper_hinge_m = Vec3::Zero();  ///< Q_i, upper frame
  Vec3 upper_axis = Vec3::UnitY();    ///< T_i, upper frame (normalised by FullGeometry)
  double upper_link_m = 0.3;          ///< m_i
  double beta_zero_offset_rad = 0.0;  ///< what the upper encoder adds to β_i
};

struct FullGeometryParams {
  std::array<FullLeg, 3> legs{};
  Vec2 boresight_offset_rad = Vec2::Zero();  ///< [ox about X, oy about Y]
};

/// The nominal mechanism of `g` in the full model: the patent's geometry exactly.
FullGeometryParams nominal_full_geometry(const MountGeometry& g) noexcept;

/// The problem of the first unusable parameter ("legs[1].upper_axis: ..."), or empty.
std::string validate(const FullGeometryParams& params);

/// A validated model with its joint-angle directions precomputed: every query is noexcept,
/// allocation-free and a few multiplications.
class FullGeometry {
 public:
  /// Throws std::invalid_argument with validate()'s message.
  explicit FullGeometry(const FullGeometryParams& params);

  const FullGeometryParams& params() const noexcept { return params_; }
  /// G_i from the lower link at α_i, base frame.
  Vec3 lower_middle_joint_m(int leg, double alpha_rad) const noexcept;
  /// G_i from the upper link at the encoder's reading, upper frame (the zero offset removed).
  Vec3 upper_middle_joint_m(int leg, double beta_measured_rad) const noexcept;
  /// The encoder's reading for a middle joint at `point` (upper frame), in (−π, π] + offset.
  double measured_beta_rad(int leg, const Vec3& point_upper_m) const noexcept;
  /// The RF boresight in the upper frame.
  const Vec3& boresight_upper() const noexcept { return boresight_upper_; }

 private:
  struct LegFrame {
    Vec3 lower_u, lower_w, upper_u, upper_w;
  };
  FullGeometryParams params_;
  std::array<LegFrame, 3> frames_{};
  Vec3 boresight_upper_ = Vec3::UnitZ();
};

}  // namespace zenith::ctl
