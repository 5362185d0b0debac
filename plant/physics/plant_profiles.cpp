// The named parameter profiles and the whole-plant range check.
#include <fmt/format.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "plant/physics/mount_deflection.hpp"
#include "plant/physics/plant_params.hpp"

namespace zenith::plant {
namespace {

constexpr std::array<std::string_view, 4> kProfileNames = {"ideal", "typical", "worn",
                                                           "misassembled"};

PlantParams typical() {
  PlantParams p;
  p.profile = "typical";
  // Crystal oscillators of +-50 ppm class; one value per encoder so that their phases wander.
  constexpr std::array<double, 3> kDriftPpm = {20.0, -35.0, 10.0};
  for (std::size_t i = 0; i < 3; ++i) p.sensors.upper[i].clock_drift_ppm = kDriftPpm[i];
  return p;
}

// No errors, no noise, no backlash, no wind, a rigid mount at its reference temperature: what is
// left is the drives' dynamics, gravity and the encoders' quantisation.
PlantParams ideal() {
  PlantParams p;
  p.profile = "ideal";
  p.physics.geometry_draw = {0.0, 0.0};
  p.physics.joint_clearance.draw = {0.0, 0.0};
  p.physics.compliance = {0.0, 0.0, 0.0};
  p.loads.thermal.timeline.clear();  // at the reference temperature
  p.sensors.draw_encoder_phases = false;
  p.sensors.mounting_draw = {0.0, 0.0};
  for (DriveParams& d : p.drives) {
    d.backlash_arcmin = 0.0;
    d.stiffness_Nm_rad = 0.0;  // rigid
    d.transmission_error_arcsec = {0.0, 0.0};
    d.motor_coulomb_Nm = d.motor_viscous_Nm_s_rad = 0.0;
    d.joint_coulomb_Nm = d.joint_viscous_Nm_s_rad = 0.0;
  }
  for (UpperEncoderParams& e : p.sensors.upper) {
    e.noise_sigma_rad = e.eccentricity_rad = e.second_harmonic_rad = 0.0;
    e.latency_ns = e.latency_jitter_ns = 0;
  }
  p.sensors.zero_offset_draw = {0.0, 0.0};
  p.site.site_draw = {0.0, 0.0};  // the site is as given: surveyed exactly
  p.loads.wind.mean_speed_m_s = 0.0;
  p.loads.wind.surface_drag_coefficient = 0.0;
  return p;
}

// Years of service: backlash and friction up, stiffness down, encoders noisier, the spherical
// joints' sockets worn open.
PlantParams worn() {
  PlantParams p = typical();
  p.profile = "worn";
  for (DriveParams& d : p.drives) {
    d.backlash_arcmin = 12.0;
    d.stiffness_Nm_rad *= 0.7;
    d.transmission_error_arcsec = {40.0, 20.0};
    d.motor_coulomb_Nm *= 2.0;
    d.motor_viscous_Nm_s_rad *= 2.0;
    d.joint_coulomb_Nm *= 2.0;
    d.joint_viscous_Nm_s_rad *= 2.0;
  }
  for (UpperEncoderParams& e : p.sensors.upper) {
    e.noise_sigma_rad *= 3.0;
    e.eccentricity_rad *= 2.0;
    e.second_harmonic_rad *= 2.0;
    e.latency_jitter_ns *= 3;
  }
  p.physics.joint_clearance.tolerance_m *= 3.0;
  return p;
}

// Every geometry error, zero offset, joint clearance, encoder mounting and site error at 1 to 1.5
// times its tolerance.
PlantParams misassembled() {
  PlantParams p = typical();
  p.profile = "misassembled";
  p.physics.geometry_draw = {1.0, 1.5};
  p.physics.joint_clearance.draw = {1.0, 1.5};
  p.sensors.zero_offset_draw = {1.0, 1.5};
  p.sensors.mounting_draw = {1.0, 1.5};
  p.site.site_draw = {1.0, 1.5};
  return p;
}

template <class F>
void prefixed(std::string_view prefix, F&& check) {
  try {
    check();
  } catch (const std::invalid_argument& ex) {
    throw std::invalid_argument(fmt::format("{}: {}", prefix, ex.what()));
  }
}

void require(bool ok, std::string_view field, std::string_view what) {
  if (!ok) throw std::invalid_argument(fmt::format("{}: {}", field, what));
}

void check_draw(const ToleranceDraw& d, std::string_view field) {
  require(std::isfinite(d.min_fraction) && std::isfinite(d.max_fraction) && d.min_fraction >= 0.0 &&
              d.min_fraction <= d.max_fraction && d.max_fraction <= 10.0,
          field, "must have 0 <= min_fraction <= max_fraction <= 10");
}

bool nonneg(double v) { return std::isfinite(v) && v >= 0.0; }

bool within(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

void check_range(double v, double lo, double hi, std::string_view field) {
  require(within(v, lo, hi), field, fmt::format("must be in [{}, {}]", lo, hi));
}

void validate_site(const SiteParams& s) {
  const SiteLimits& l = kSiteLimits;
  check_range(s.heading_deg, -l.heading_deg, l.heading_deg, "site.heading_deg");
  check_range(s.tilt_about_x_deg, -l.tilt_deg, l.tilt_deg, "site.tilt_about_x_deg");
  check_range(s.tilt_about_y_deg, -l.tilt_deg, l.tilt_deg, "site.tilt_about_y_deg");
  if (s.latitude_deg) check_range(*s.latitude_deg, -90.0, 90.0, "site.latitude_deg");
  if (s.longitude_deg) check_range(*s.longitude_deg, -180.0, 180.0, "site.longitude_deg");
  if (s.height_m) check_range(*s.height_m, l.min_height_m, l.max_height_m, "site.height_m");
  check_range(s.heading_tolerance_deg, 0.0, l.heading_tolerance_deg, "site.heading_tolerance_deg");
  check_range(s.levelling_tolerance_deg, 0.0, l.levelling_tolerance_deg,
              "site.levelling_tolerance_deg");
  check_draw(s.site_draw, "site.site_draw");
}

}  // namespace

std::span<const std::string_view> profile_names() noexcept { return kProfileNames; }

PlantParams profile(std::string_view name) {
  if (name == "ideal") return ideal();
  if (name == "typical") return typical();
  if (name == "worn") return worn();
  if (name == "misassembled") return misassembled();
  throw std::invalid_argument(fmt::format("unknown plant profile \"{}\" (expected one of: {})",
                                          name, fmt::join(kProfileNames, ", ")));
}

void validate(const PlantParams& params) {
  const PhysicsParams& ph = params.physics;
  require(ph.step_ns > 0, "physics.step_ns", "must be > 0");
  require(ph.substeps >= 1 && ph.substeps <= 64, "physics.substeps", "must be in 1..64");
  require(ph.step_ns % ph.substeps == 0, "physics.substeps", "must divide step_ns");
  require(ph.kinematics_every_steps >= 1, "physics.kinematics_every_steps", "must be >= 1");
  require(std::isfinite(ph.linearisation_limit_rad) && ph.linearisation_limit_rad > 0.0,
          "physics.linearisation_limit_rad", "must be > 0");
  require(std::isnan(ph.initial_joint_rad) || std::abs(ph.initial_joint_rad) < 3.2,
          "physics.initial_joint_rad", "must be NaN (home) or an angle in (-pi, pi)");
  const GeometryTolerances& t = ph.geometry_tolerance;
  require(nonneg(t.hinge_position_m) && nonneg(t.hinge_radius_m) && nonneg(t.axis_tilt_rad) &&
              nonneg(t.link_length_m) && nonneg(t.boresight_offset_rad),
          "physics.geometry_tolerance", "every tolerance must be >= 0");
  check_draw(ph.geometry_draw, "physics.geometry_draw");
  prefixed("physics.joint_clearance", [&] { validate(ph.joint_clearance); });
  check_draw(ph.joint_clearance.draw, "physics.joint_clearance.draw");
  prefixed("physics.compliance", [&] { validate(ph.compliance); });
  for (std::size_t i = 0; i < 3; ++i) {
    prefixed(fmt::format("drives[{}]", i), [&] { validate(params.drives[i]); });
    prefixed(fmt::format("sensors.upper_encoder[{}]", i),
             [&] { validate(params.sensors.upper[i]); });
    prefixed(fmt::format("sensors.motor_encoder[{}]", i),
             [&] { validate(params.sensors.motor[i]); });
  }
  require(nonneg(params.sensors.upper_zero_tolerance_rad), "sensors.upper_zero_tolerance_rad",
          "must be >= 0");
  require(nonneg(params.sensors.homing_tolerance_joint_rad), "sensors.homing_tolerance_joint_rad",
          "must be >= 0");
  check_draw(params.sensors.zero_offset_draw, "sensors.zero_offset_draw");
  require(within(params.sensors.mounting_offset_tolerance_m, 0.0, 1e-3),
          "sensors.mounting_offset_tolerance_m", "must be in [0, 0.001]");
  require(within(params.sensors.mounting_tilt_tolerance_rad, 0.0, 0.1),
          "sensors.mounting_tilt_tolerance_rad", "must be in [0, 0.1]");
  check_draw(params.sensors.mounting_draw, "sensors.mounting_draw");
  prefixed("loads.payload", [&] { validate(params.loads.payload); });
  prefixed("loads.wind", [&] { validate(params.loads.wind); });
  prefixed("loads.thermal", [&] { validate(params.loads.thermal); });
  validate_site(params.site);
}

}  // namespace zenith::plant
