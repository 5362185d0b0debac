// The ideal mount's leg geometry in the mount frame, shared by the controller's IK and its
// forward-conditioning check (conventions.hpp: hinges at 0°, 120°, 240°, α from −e_i).
#pragma once

#include <array>
#include <cmath>

#include "controller/kinematics/boresight.hpp"
#include "controller/kinematics/mount_geometry.hpp"

namespace zenith::ctl::leg {

/// Unit vectors e_i towards the hinges.
inline const std::array<Vec3, 3> kHingeDirections = {
    Vec3(1.0, 0.0, 0.0),
    Vec3(-0.5, 0.5 * std::sqrt(3.0), 0.0),
    Vec3(-0.5, -0.5 * std::sqrt(3.0), 0.0),
};

/// Lower revolute axis t_i = z × e_i, tangent to the hinge circle.
inline Vec3 hinge_axis(int leg) noexcept { return Vec3::UnitZ().cross(kHingeDirections[leg]); }

/// Middle joint G_i = R e_i + L(−cos α e_i + sin α z).
inline Vec3 middle_joint(const MountGeometry& g, int leg, double alpha_rad) noexcept {
  const double r = g.hinge_radius_m - g.link_length_m * std::cos(alpha_rad);
  return r * kHingeDirections[leg] + g.link_length_m * std::sin(alpha_rad) * Vec3::UnitZ();
}

/// Unit velocity of the middle joint as α grows: ∂G/∂α / L.
inline Vec3 middle_joint_velocity(int leg, double alpha_rad) noexcept {
  return std::sin(alpha_rad) * kHingeDirections[leg] + std::cos(alpha_rad) * Vec3::UnitZ();
}

}  // namespace zenith::ctl::leg
