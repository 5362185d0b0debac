// How the mount gives under its load: the clearance of the spherical (middle) joints, the
// compliance of the links, and the compliance of the reflector on the upper platform.
//
// Each middle joint carries a force F_i (lower link on upper link, mechanism_statics.hpp). With
// them the centre of the upper link's joint sits away from the rigid lower link's end by
//   o_i = -(K_lower + K_upper) F_i - c_i F_i / sqrt(|F_i|^2 + F_s^2)
//   K = k_axial n n^T + k_bending (I - n n^T)          n the link's direction
// - clearance c_i: the ball sits against the side of its socket the force pushes it to, so the
//   two links' joint centres part by c_i along -F_i (the same whichever link holds the ball).
//   When the force reverses (wind, gravity's direction turning over a pass) the ball crosses the
//   gap; F_s (contact_force_N) makes the crossing smooth, since below it friction and the joint's
//   seal decide rather than the load. A load that only grows or shrinks does not move it;
// - link compliance: each link's end deflects by its compliance x the force on it (-F_i on the
//   lower link, F_i on the upper): a cantilever across the link, a bar along it. Platform
//   bending at the hinges is lumped in with the links.
// The offsets go into the solve (MechanismGeometry::set_link_end_offsets), so the mechanism
// closes exactly with them, and the upper joint angles the encoders read are those of the
// deformed mechanism. The plant updates them from the load at each full solve (at least every
// kinematics_every_steps steps), for the next.
//
// The reflector and its support turn on the upper platform by phi = k_reflector M, M the load's
// moment about C (the payload's weight and the wind): the boresight is R exp([phi]x) b. The upper
// encoders do not see this one.
#pragma once

#include <Eigen/Core>
#include <array>

#include "plant/kinematics/forward_solver.hpp"
#include "plant/kinematics/mechanism_geometry.hpp"
#include "plant/physics/mechanism_statics.hpp"
#include "plant/physics/plant_params.hpp"

namespace zenith::plant {

/// The offsets o_i above, in each lower link's frame (MechanismGeometry), m. linearisation: at
/// (alpha, the solved pose), for the upper links' directions; geometry: the one solved.
LinkEndOffsets middle_joint_offsets_m(const MechanismGeometry& geometry,
                                      const JointAngles& alpha_rad,
                                      const MechanismLinearisation& linearisation,
                                      const std::array<Eigen::Vector3d, kNumLegs>& force_N,
                                      const std::array<double, kNumLegs>& clearance_m,
                                      double contact_force_N,
                                      const ComplianceParams& compliance) noexcept;

/// The reflector's rotation on the platform, base frame, rad.
inline Eigen::Vector3d reflector_rotation_rad(const ComplianceParams& compliance,
                                              const Eigen::Vector3d& moment_about_c_Nm) noexcept {
  return compliance.reflector_rad_per_Nm * moment_about_c_Nm;
}

/// A unit direction turned by a small rotation phi (first order, renormalised).
inline Eigen::Vector3d turned(const Eigen::Vector3d& direction,
                              const Eigen::Vector3d& phi_rad) noexcept {
  return (direction + phi_rad.cross(direction)).normalized();
}

/// Throws std::invalid_argument naming the field.
void validate(const JointClearanceParams& clearance);
void validate(const ComplianceParams& compliance);

}  // namespace zenith::plant
