// Reads the plant's mechanism geometry (nominal dimensions + errors) from YAML. The `geometry:`
// mapping is self-contained so that the plant emulator's config can embed it as a section and
// hand the node to parse_geometry_node(). Example with every field:
// plant/config/geometry_example.yaml.
//
//   geometry:                          # all fields optional; absent = nominal / zero error
//     hinge_radius_m: 0.100            # nominal R (> 0)
//     link_length_m: 0.080             # nominal L (> 0)
//     platform_separation_m: 0.030     # home-pose H, 0 < H < 2L
//     lower_hinge_radius_error_m: 0.0  # R + this for the lower hinges (> -R)
//     upper_hinge_radius_error_m: 0.0
//     boresight_offset_rad: [0, 0]     # reflector offset about X, Y (|angle| <= 0.5)
//     legs:                            # absent, or exactly 3 entries (legs[0] = leg 1 at 0°)
//       - lower_hinge_offset_m: [dx, dy, dz]   # base frame
//         upper_hinge_offset_m: [dx, dy, dz]   # upper frame
//         lower_axis_tilt_rad: [a, b]          # about e_i, about z (|angle| <= 0.5)
//         upper_axis_tilt_rad: [a, b]          # about E_i, about Z
//         lower_link_error_m: 0.0              # L + this (> -L)
//         upper_link_error_m: 0.0
//
// Unknown or duplicate keys, wrong types, quoted numbers, non-finite numbers, wrong list lengths
// and out-of-range values are errors. Every message reads
//   <source>:<line>: <field path>: <what was expected>, got <what was found>
// e.g. `geom.yaml:7: geometry.legs[1].lower_link_error_m: expected a number, got "abc"`
// (line 1-based; list indices 0-based).
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <stdexcept>
#include <string_view>

#include "plant/kinematics/mechanism_geometry.hpp"
#include "plant/kinematics/nominal_geometry.hpp"

namespace zenith::plant {

class GeometryFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Contents of a `geometry:` section.
struct GeometryConfig {
  double hinge_radius_m = nominal::kHingeRadius_m;
  double link_length_m = nominal::kLinkLength_m;
  double platform_separation_m = nominal::kPlatformSeparation_m;
  GeometryErrors errors{};

  /// The geometry model (validated already by the parser; may throw std::invalid_argument for a
  /// config built by hand).
  MechanismGeometry geometry() const {
    return MechanismGeometry::with_errors(errors, hinge_radius_m, link_length_m);
  }
};

/// Reads a file whose root mapping holds exactly one key, `geometry`. Messages name `path` as
/// given. Throws GeometryFileError.
GeometryConfig load_geometry_file(const std::filesystem::path& path);

/// Same, from text; `source_name` stands for the file name in messages.
GeometryConfig parse_geometry_string(std::string_view yaml_text, std::string_view source_name);

/// Parses an already loaded `geometry` node (for configs that embed the section). `field_path`
/// prefixes field names in messages. A null node means "all defaults".
GeometryConfig parse_geometry_node(const YAML::Node& geometry, std::string_view source_name,
                                   std::string_view field_path = "geometry");

}  // namespace zenith::plant
