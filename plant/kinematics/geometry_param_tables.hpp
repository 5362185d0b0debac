// The keys of the `geometry:` section (geometry_file.hpp), declared once. The nominal dimensions
// are scalar rows of the table mechanism (tools/config/param_table.hpp), whose ranges the reader
// takes. The errors do not fit such a row: each is a vector (per leg, or the boresight's two
// angles) or a number whose bound is another key (a radius error > −hinge_radius_m, a link error
// > −link_length_m), so they are declared as GeometryKey with their bound in words; the reader
// checks those bounds once the whole section is read. docs/plant.md's geometry tables are
// generated from both (zenith-plant-config-docs).
#pragma once

#include <array>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "plant/kinematics/geometry_file.hpp"
#include "tools/config/param_table.hpp"

namespace zenith::plant::params {

using namespace config::params;  // the table mechanism

/// Largest |angle| of an axis tilt or of the boresight offset.
inline constexpr double kMaxErrorAngle_rad = 0.5;

/// hinge_radius_m, link_length_m, platform_separation_m (also < 2 × link_length_m).
std::span<const Param<GeometryConfig>> geometry_params();

/// A key that is no scalar row of a fixed range.
struct GeometryKey {
  std::string_view key;
  int count;  ///< of numbers; 1: a single number
  std::string_view unit;
  std::string_view bound;  ///< in words; empty: none, or within ±kMaxErrorAngle_rad for rad
  std::string_view meaning;
};
/// The section's error keys, in the file's order (after the nominal dimensions, before legs).
inline constexpr std::array<GeometryKey, 3> kErrorKeys{{
    {"lower_hinge_radius_error_m", 1, "m", "> −hinge_radius_m", "R + this for the lower hinges"},
    {"upper_hinge_radius_error_m", 1, "m", "> −hinge_radius_m", "R + this for the upper hinges"},
    {"boresight_offset_rad", 2, "rad", "", "reflector offset about X, Y"},
}};
/// The keys of each of the 3 mappings under legs: (legs[0] = leg 1 at 0°).
inline constexpr std::array<GeometryKey, 6> kLegKeys{{
    {"lower_hinge_offset_m", 3, "m", "", "lower hinge's offset, base frame"},
    {"upper_hinge_offset_m", 3, "m", "", "upper hinge's offset, upper frame"},
    {"lower_axis_tilt_rad", 2, "rad", "", "lower axis tilt about e_i, about z"},
    {"upper_axis_tilt_rad", 2, "rad", "", "upper axis tilt about E_i, about Z"},
    {"lower_link_error_m", 1, "m", "> −link_length_m", "L + this for the lower link"},
    {"upper_link_error_m", 1, "m", "> −link_length_m", "L + this for the upper link"},
}};

/// The section's keys in the file's order, for the reader's check of unknown keys.
std::vector<std::string_view> geometry_keys();
std::vector<std::string_view> leg_keys();

/// The rows of docs/plant.md's geometry table with the values of `g`.
std::vector<DocRow> geometry_rows(const GeometryConfig& g);

}  // namespace zenith::plant::params
