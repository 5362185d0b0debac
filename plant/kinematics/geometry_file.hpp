// Reads the plant's mechanism geometry (nominal dimensions + errors) from YAML. The `geometry:`
// mapping is self-contained so that the plant emulator's config can embed it as a section and
// hand the node to parse_geometry_node(). Its keys, units and bounds are declared once in
// geometry_param_tables.hpp, the nominal values below (docs/plant.md's `geometry:` table is
// generated from both); an example with every field: plant/config/geometry_example.yaml. All fields are
// optional (absent = nominal / zero error); `legs:` is absent or exactly 3 mappings (legs[0] =
// leg 1 at 0°).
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
