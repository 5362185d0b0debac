// The controller's model of the mount: the ideal, symmetric 3RSR of the patent. The controller
// is configured with these three numbers, exactly as a real ACU would be.
#pragma once

#include <string>

namespace zenith::ctl {

struct MountGeometry {
  double hinge_radius_m = 0.100;         ///< R: radius of both hinge circles
  double link_length_m = 0.300;          ///< L: all six links
  double platform_separation_m = 0.330;  ///< H: |OC|, held constant by the IK
};

/// The default geometry; the analysis behind it is in docs/geometry.md.
inline constexpr MountGeometry kDefaultMountGeometry{};

/// Checks that a geometry is usable (finite, positive, H < 2L). Returns an empty string when it
/// is, otherwise a message naming the offending field. Not for the real-time path.
std::string validate(const MountGeometry& geometry);

/// Home joint angle asin(H / 2L): all α = β at azimuth 0, elevation 90°.
double home_joint_angle_rad(const MountGeometry& geometry) noexcept;

}  // namespace zenith::ctl
