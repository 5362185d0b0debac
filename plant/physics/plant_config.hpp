// Reads the plant-model part of the plant config from YAML: a profile plus overrides of any field.
//
//   profile: typical                 # ideal | typical | worn | misassembled (default: typical)
//   ideal_mount: true                # no build, assembly or site errors (ideal_mount.hpp)
//   physics:                         # PhysicsParams (plant_params.hpp)
//     seed: 42
//     geometry_tolerance: {hinge_position_m: 5e-5}
//     geometry_draw: {min_fraction: 0, max_fraction: 1}
//     joint_clearance: {radial_m: [0, 0, 0], tolerance_m: 1e-5, draw: {...}, contact_force_N: 1}
//     compliance: {link_bending_m_per_N: 2.6e-8, link_axial_m_per_N: 8e-10,
//                  reflector_rad_per_Nm: 5e-6}
//   drives:                          # DriveParams (drive_params.hpp) for all three drives ...
//     backlash_arcmin: 4
//     legs:                          # ... and per drive (absent, or exactly 3 entries)
//       - {backlash_arcmin: 6}
//       - {}
//       - {}
//   sensors:
//     upper_encoder: {resolution_bits: 17, legs: [...]}   # UpperEncoderParams, same pattern
//     motor_encoder: {counts_per_rev: 131072}             # MotorEncoderParams, same pattern
//     upper_zero_tolerance_rad: 1.5e-4
//     homing_tolerance_joint_rad: 1e-4
//     zero_offset_draw: {min_fraction: 0, max_fraction: 1}
//     draw_encoder_phases: true                          # true | false only
//     mounting_offset_tolerance_m: 1e-5
//     mounting_tilt_tolerance_rad: 8.7e-3
//     mounting_draw: {min_fraction: 0, max_fraction: 1}
//   loads:
//     payload: {mass_kg: 6, com_upper_m: [0, 0, 0.1]}     # PayloadParams
//     wind: {mean_speed_m_s: 8}                          # WindParams
//     thermal:                                           # ThermalParams
//       reference_c: 20
//       timeline: [{at_s: 0, uniform_c: 25, gradient_c: 2, gradient_azimuth_deg: 0}]
//   site:                            # SiteParams: where the mount stands
//     heading_deg: 20                # site azimuth of the mount's +x (clockwise from north)
//     tilt_about_x_deg: 0            # levelling error about the mount's x, then y
//     tilt_about_y_deg: 0
//     latitude_deg: 52.0             # latitude_deg, longitude_deg, height_m: for the record
//     heading_tolerance_deg: 0.2     # what the survey left unknown, drawn from the seed
//     levelling_tolerance_deg: 0.01
//     site_draw: {min_fraction: 0, max_fraction: 1}
//
// Keys are the C++ field names (units in the names). Unknown or duplicate keys, wrong types,
// quoted numbers, non-finite numbers, wrong list lengths and out-of-range values are errors, as
// are combinations the models reject. Every message reads
//   <source>:<line>: <field path>: <what was expected>, got <what was found>
// e.g. `plant.yaml:7: drives.legs[1].backlash_arcmin: expected a number in [0, 120], got "abc"`.
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <filesystem>
#include <initializer_list>
#include <stdexcept>
#include <string_view>

#include "plant/kinematics/geometry_file.hpp"
#include "plant/physics/plant_params.hpp"

namespace zenith::plant {

class PlantConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The plant-model keys of a plant config (profile, ideal_mount, physics, drives, sensors, loads,
/// site).
inline constexpr std::array<std::string_view, 7> kPlantModelKeys = {
    "profile", "ideal_mount", "physics", "drives", "sensors", "loads", "site",
};

/// Reads the plant-model keys of `config`, a mapping (or null: the default profile). Other keys
/// are errors unless listed in `other_keys` (the sections the caller reads itself, e.g.
/// "geometry", "canopen"). Throws PlantConfigError.
PlantParams parse_plant_model_node(const YAML::Node& config, std::string_view source_name,
                                   std::initializer_list<std::string_view> other_keys = {});

/// A whole plant-model file: the keys above plus an optional `geometry:` section
/// (plant/kinematics/geometry_file.hpp).
struct PlantModelConfig {
  PlantParams params;
  GeometryConfig geometry;
};

/// Parses such a file's text; `source_name` stands for the file name in messages.
PlantModelConfig parse_plant_model_string(std::string_view yaml_text, std::string_view source_name);
/// Reads such a file. Throws PlantConfigError (geometry errors come as GeometryFileError).
PlantModelConfig load_plant_model_file(const std::filesystem::path& path);

}  // namespace zenith::plant
