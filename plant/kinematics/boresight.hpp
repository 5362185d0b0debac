// True RF boresight of the plant (ground truth for the bench's pointing-error metric): the
// direction the reflector points, from the solved upper platform pose and the reflector offset.
//
// Conventions (DESIGN.md §2): azimuth = atan2(b_y, b_x) in [0°, 360°), from x towards y; zenith
// angle gamma = angle between b and z, computed as atan2(hypot(b_x, b_y), b_z) (accurate near
// zenith, unlike acos); elevation = 90° - gamma. When b is at zenith (hypot(b_x, b_y) <=
// kZenithHorizontalEpsilon, i.e. within rounding noise of a solved pose) the azimuth is 0.
#pragma once

#include <Eigen/Core>

#include "plant/kinematics/forward_solver.hpp"
#include "plant/kinematics/mechanism_geometry.hpp"

namespace zenith::plant {

/// Horizontal component below which a direction counts as exactly zenith (azimuth 0).
inline constexpr double kZenithHorizontalEpsilon = 1e-12;  // ~6e-11 deg

struct Pointing {
  Eigen::Vector3d direction_base = Eigen::Vector3d::UnitZ();  ///< unit, base frame
  double azimuth_deg = 0.0;                                   ///< [0, 360)
  double elevation_deg = 90.0;                                ///< 90 - zenith angle
  double zenith_angle_deg = 0.0;                              ///< gamma, [0, 180]
};

/// RF boresight as a unit vector in the base frame: R * b_upper.
Eigen::Vector3d boresight_base(const MechanismGeometry& geometry,
                               const PlatformPose& pose) noexcept;

/// Azimuth / elevation / zenith angle of a base-frame direction (normalised here; a zero or
/// non-finite vector gives NaN angles).
Pointing pointing_of(const Eigen::Vector3d& direction_base) noexcept;

/// True boresight pointing of the platform pose.
Pointing true_boresight(const MechanismGeometry& geometry, const PlatformPose& pose) noexcept;

}  // namespace zenith::plant
