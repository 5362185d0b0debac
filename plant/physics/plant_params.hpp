// Everything that defines one emulated plant, as plain data: the physics settings (seed, rates,
// geometry tolerances), the three drives, the sensors, the loads and the site. profile() gives the
// named starting points (ideal, typical, worn, misassembled); plant_config.hpp reads them from YAML
// with overrides. Defaults (= the typical profile) and their sources: docs/plant-model.md.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "plant/physics/drive_params.hpp"
#include "plant/physics/payload.hpp"
#include "plant/sensors/motor_encoder.hpp"
#include "plant/sensors/upper_encoder.hpp"

namespace zenith::plant {

/// Manufacturing tolerances of the mechanism (each a +- bound per component).
struct GeometryTolerances {
  double hinge_position_m = 5e-5;        ///< each coordinate of each hinge
  double hinge_radius_m = 3e-5;          ///< lower and upper hinge circle radius
  double axis_tilt_rad = 2e-4;           ///< each tilt angle of each joint axis
  double link_length_m = 2e-5;           ///< each link
  double boresight_offset_rad = 8.7e-4;  ///< reflector on the platform (0.05 deg)
};

/// How errors are drawn from tolerances: |error| uniform in [min_fraction, max_fraction] x
/// tolerance, with a random sign. {0, 0} draws nothing (the explicit values only).
struct ToleranceDraw {
  double min_fraction = 0.0;
  double max_fraction = 0.0;
};

/// Radial clearance of the spherical (middle) joints: the ball sits against the side of its socket
/// that the joint's force pushes it to (mount_deflection.hpp). A clearance c is the ball centre's
/// offset from the socket's when pushed to one side: half the bearing's radial internal
/// clearance (its total play), since a reversed load moves the ball by 2 c.
struct JointClearanceParams {
  std::array<double, 3> radial_m{};  ///< explicit clearance of each joint (the draw is added)
  double tolerance_m = 1e-5;         ///< the clearance a joint may have (drawn within 0..it)
  ToleranceDraw draw{0.0, 1.0};
  /// Joint force below which the ball's side is not yet decided: the offset is
  /// c F / sqrt(|F|^2 + contact_force_N^2), so the ball crosses the gap smoothly as F reverses.
  double contact_force_N = 1.0;
};

/// Elastic deflection of the mount under its loads (mount_deflection.hpp).
struct ComplianceParams {
  double link_bending_m_per_N = 2.6e-8;  ///< each link's end, across the link, per N on it
  double link_axial_m_per_N = 8e-10;     ///< each link's end, along the link
  /// The reflector and its support on the upper platform turn by this x the load's moment about C
  /// (the upper encoders do not see it).
  double reflector_rad_per_Nm = 5e-6;
};

struct PhysicsParams {
  std::uint64_t seed = 1;            ///< every random draw of the plant derives from it
  std::int64_t step_ns = 1'000'000;  ///< physics step (1 kHz)
  int substeps = 4;                  ///< drive loop / mechanics substeps per step (4 kHz)
  /// Full forward solve at least every this many steps, and whenever alpha moved more than
  /// linearisation_limit_rad since the last one; in between beta and the pose are the solve's
  /// first-order update (plant_physics.hpp). 1 = solve every step.
  int kinematics_every_steps = 10;
  double linearisation_limit_rad = 1e-3;
  /// Initial alpha of all three joints; NaN = the home angle asin(H / 2L).
  double initial_joint_rad = std::numeric_limits<double>::quiet_NaN();
  GeometryTolerances geometry_tolerance;
  ToleranceDraw geometry_draw{0.0, 1.0};
  JointClearanceParams joint_clearance;
  ComplianceParams compliance;
};

struct SensorParams {
  std::array<UpperEncoderParams, 3> upper{};
  std::array<MotorEncoderParams, 3> motor{};
  double upper_zero_tolerance_rad = 1.5e-4;  ///< encoder zeroing at assembly (~1.6 counts)
  double homing_tolerance_joint_rad = 1e-4;  ///< drive homing, joint side
  ToleranceDraw zero_offset_draw{0.0, 1.0};  ///< applies to both kinds of zero offset
  /// Each upper encoder's eccentricity and second-harmonic phases drawn uniformly in [0, 2 pi)
  /// and added to the given ones (false: the given phases only).
  bool draw_encoder_phases = true;
  /// Mounting of each upper encoder on its joint (UpperEncoderParams' mounting_*): radial offset
  /// and tilt of the encoder's shaft against the joint's axis, each drawn within its tolerance in a
  /// uniformly drawn direction and added to the given ones.
  double mounting_offset_tolerance_m = 1e-5;
  double mounting_tilt_tolerance_rad = 8.7e-3;
  ToleranceDraw mounting_draw{0.0, 1.0};
};

/// Where the mount stands (plant/kinematics/site_frame.hpp has the conventions). The given values
/// are what the installer surveyed, which is what the controller is told; the draw adds what the
/// survey left unknown: true heading = heading_deg + a heading draw, true tilts = the given tilts
/// + one levelling draw per axis.
struct SiteParams {
  double heading_deg = 0.0;       ///< site azimuth of the mount's +x axis, clockwise from north
  double tilt_about_x_deg = 0.0;  ///< levelling error about the mount's x axis (applied first)
  double tilt_about_y_deg = 0.0;  ///< levelling error about the mount's y axis
  /// For the record only (reported with the draw; no effect on the physics).
  std::optional<double> latitude_deg, longitude_deg, height_m;
  double heading_tolerance_deg = 0.2;     ///< residual of the heading survey
  double levelling_tolerance_deg = 0.01;  ///< residual of the levelling, per axis
  ToleranceDraw site_draw{0.0, 1.0};
};

/// The ranges validate() and the YAML reader accept for SiteParams (symmetric where no min).
struct SiteLimits {
  double heading_deg = 360.0;  ///< +-
  double tilt_deg = 10.0;      ///< +-, each tilt
  double min_height_m = -1000.0, max_height_m = 10000.0;
  double heading_tolerance_deg = 10.0;
  double levelling_tolerance_deg = 1.0;
};
inline constexpr SiteLimits kSiteLimits{};

struct PlantParams {
  std::string profile = "typical";  ///< the profile these started from (informational)
  /// A perfectly built, assembled and sited mount with the profile's drives, encoders and loads:
  /// every error of the build, assembly and site is off (ideal_mount.hpp says which).
  bool ideal_mount = false;
  PhysicsParams physics;
  std::array<DriveParams, 3> drives{};
  SensorParams sensors;
  LoadParams loads;
  SiteParams site;
};

/// The named profiles: ideal, typical, worn, misassembled. Throws std::invalid_argument for any
/// other name (the message lists the valid ones).
PlantParams profile(std::string_view name);
std::span<const std::string_view> profile_names() noexcept;

/// Checks what the constructors would reject, naming the field (std::invalid_argument).
void validate(const PlantParams& params);

}  // namespace zenith::plant
