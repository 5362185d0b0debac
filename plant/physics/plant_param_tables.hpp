// The keys of the plant-model file (plant_config.hpp), declared once: key, unit, range, meaning
// and field (tools/config/param_table.hpp). The reader takes its ranges from here and
// docs/plant.md's parameter tables are generated from here (zenith-plant-config-docs). The keys
// that are lists, draws or optional are declared as ListParam next to the tables.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "plant/physics/plant_params.hpp"
#include "tools/config/param_table.hpp"

namespace zenith::plant::params {

using namespace config::params;  // the table mechanism

std::span<const Param<DriveParams>> drive_params();
std::span<const Param<UpperEncoderParams>> upper_encoder_params();
std::span<const Param<MotorEncoderParams>> motor_encoder_params();
std::span<const Param<GeometryTolerances>> tolerance_params();
std::span<const Param<JointClearanceParams>> clearance_params();
std::span<const Param<ComplianceParams>> compliance_params();
/// physics: but seed (an unsigned 64-bit number) and the sub-mappings.
std::span<const Param<PhysicsParams>> physics_params();
/// sensors: but the encoders' sub-mappings and the draws.
std::span<const Param<SensorParams>> sensor_params();
std::span<const Param<PayloadParams>> payload_params();
std::span<const Param<WindParams>> wind_params();
/// thermal: but the timeline.
std::span<const Param<ThermalParams>> thermal_params();
std::span<const Param<ThermalPoint>> thermal_point_params();
/// site: but the optional keys and the draw.
std::span<const Param<SiteParams>> site_params();

/// A key the tables above cannot hold: a list of numbers, or a number that may be absent.
struct ListParam {
  std::string_view key;
  std::string_view unit;
  Range range;  ///< of each number
  std::string_view meaning;
};
inline constexpr ListParam kTransmissionErrorArcsec{
    "transmission_error_arcsec", "arcsec", Range::at_least(0.0, 3600.0),
    "amplitudes once and twice per output revolution"};
inline constexpr ListParam kTransmissionErrorPhase{"transmission_error_phase_rad", "rad",
                                                   Range::at_least(-10.0, 10.0), "their phases"};
inline constexpr ListParam kClearanceRadial{"radial_m", "m", Range::at_least(0.0, 1e-3),
                                            "explicit clearance of each joint (the draw is added)"};
inline constexpr ListParam kComUpper{"com_upper_m", "m", Range::at_least(-10.0, 10.0),
                                     "centre of mass, upper frame"};
inline constexpr ListParam kInertiaCom{"inertia_com_kg_m2", "kg m²", Range::at_least(0.0, 1e4),
                                       "principal, about the CoM, along X Y Z"};
inline constexpr ListParam kCentreOfPressure{"centre_of_pressure_upper_m", "m",
                                             Range::at_least(-10.0, 10.0),
                                             "where the wind force acts, upper frame"};
inline constexpr ListParam kLatitude{"latitude_deg", "°", Range::at_least(-90.0, 90.0),
                                     "for the record only"};
inline constexpr ListParam kLongitude{"longitude_deg", "°", Range::at_least(-180.0, 180.0),
                                      "for the record only"};
inline constexpr ListParam kHeight{
    "height_m", "m", Range::at_least(kSiteLimits.min_height_m, kSiteLimits.max_height_m),
    "for the record only"};
/// Each fraction of a ToleranceDraw.
inline constexpr Range kDrawFraction = Range::at_least(0.0, 10.0);

/// The rows of docs/plant.md's table of `section` (physics, drives, sensors, loads, site) with
/// the values of `p`; throws std::invalid_argument for another name.
std::vector<DocRow> plant_rows(std::string_view section, const PlantParams& p);

}  // namespace zenith::plant::params
