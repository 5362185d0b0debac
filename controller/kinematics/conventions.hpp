// Pointing and joint-angle conventions of the controller, in one place.
//
// Mount (base) frame O-xyz, per the patent §0036: origin at the centre of the lower hinge
// circle, x towards the midpoint P1 of lower revolute joint 1, z up, y by the right-hand rule.
// Lower hinges sit at theta_i = 0°, 120°, 240° (e_i = (cos theta_i, sin theta_i, 0)).
//
// Upper frame C-XYZ: origin at the centre of the upper hinge circle, X towards Q1, Z along the
// boresight. At the home pose the two frames are parallel and |OC| = H.
//
// Pointing: the boresight unit vector b (= Z) in the mount frame.
//   azimuth   az = atan2(b_y, b_x), from x towards y, in [0, 2π); 0 at exactly zenith;
//   elevation el = π/2 − γ, where γ = acos(b_z) is the zenith angle.
//
// Joint angles, per the patent §0029:
//   α_i (lower joint, driven): angle of the lower link from the inward horizontal (−e_i),
//       positive with the middle joint above the lower platform;
//       G_i = R e_i + L(−cos α_i e_i + sin α_i z).
//   β_i (upper joint, absolute encoder): angle of the upper link from the upper platform's
//       inward horizontal, positive with the middle joint below the upper platform;
//       in upper coordinates G_i = R E_i + L(−cos β_i E_i − sin β_i Z).
//
// Ideal motion is mirror-symmetric about the mid-plane through G_1..G_3 (unit normal n with
// n·z > 0, distance H/2 from O): β_i = α_i and b = 2(n·z)n − z. Hence n is the half-way vector
// between z and b, its tilt is γ/2 and its azimuth is the boresight's.
#pragma once

#include <array>
#include <numbers>

namespace zenith::ctl {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

constexpr double deg_to_rad(double deg) noexcept { return deg * (kPi / 180.0); }
constexpr double rad_to_deg(double rad) noexcept { return rad * (180.0 / kPi); }

/// Wraps an angle to [0, 2π).
double wrap_two_pi(double angle_rad) noexcept;

/// A pointing direction in mount azimuth and elevation.
struct Pointing {
  double az_rad = 0.0;  ///< [0, 2π), from x towards y
  double el_rad = 0.0;  ///< π/2 − zenith angle
};

/// The three joint angles of one side (α lower or β upper), leg order 1, 2, 3.
using JointAngles = std::array<double, 3>;

}  // namespace zenith::ctl
