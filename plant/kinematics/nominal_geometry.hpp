// Nominal (design) dimensions of the 3RSR mount: the single place where the plant's default
// geometry lives. Everything else (geometry model, YAML defaults, tests) takes its numbers from
// here. See docs DESIGN.md §2 for the frames and the mechanism equations.
#pragma once

#include <array>
#include <cmath>
#include <numbers>

namespace zenith::plant::nominal {

/// Radius of both hinge circles (lower and upper platform), m.
inline constexpr double kHingeRadius_m = 0.100;
/// Length of all six links, m.
inline constexpr double kLinkLength_m = 0.300;
/// |OC| at the home pose (all alpha = beta = asin(H / 2L)), m. The plant does not hold it
/// constant; it only defines the home pose and the solver's cold-start guess.
inline constexpr double kPlatformSeparation_m = 0.330;

/// Hinge angles theta_i of legs 1..3 about z (lower) / Z (upper), rad.
inline constexpr std::array<double, 3> kHingeAngles_rad = {0.0, 2.0 * std::numbers::pi / 3.0,
                                                           4.0 * std::numbers::pi / 3.0};

/// Home joint angle alpha = beta = asin(H / 2L), rad. Precondition: 0 < H < 2L.
inline double home_joint_angle_rad(double platform_separation_m, double link_length_m) {
  return std::asin(platform_separation_m / (2.0 * link_length_m));
}

}  // namespace zenith::plant::nominal
