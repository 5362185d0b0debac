// Geometry-error and zero-offset draws within tolerances (see the header).
#include "plant/physics/assembly_draw.hpp"

#include <cmath>
#include <numbers>

#include "plant/sensors/deterministic_random.hpp"

namespace zenith::plant {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Magnitude and direction of the sum of two (magnitude, direction) vectors.
void add_polar(double& magnitude, double& phase_rad, double drawn, double drawn_phase_rad) {
  const double x = magnitude * std::cos(phase_rad) + drawn * std::cos(drawn_phase_rad);
  const double y = magnitude * std::sin(phase_rad) + drawn * std::sin(drawn_phase_rad);
  magnitude = std::hypot(x, y);
  phase_rad = std::atan2(y, x);
}

// |error| uniform in [min, max] x tolerance, random sign. Always two draws per value, so that the
// sequence does not depend on the tolerances.
double draw(Rng& rng, double tolerance, const ToleranceDraw& how) {
  const double sign = rng.uniform01() < 0.5 ? -1.0 : 1.0;
  const double fraction = rng.uniform(how.min_fraction, how.max_fraction);
  return sign * fraction * tolerance;
}

}  // namespace

double draw_error(Rng& rng, double tolerance, const ToleranceDraw& how) noexcept {
  return draw(rng, tolerance, how);
}

std::uint64_t plant_stream_seed(const PlantParams& params, PlantStream stream, int leg) noexcept {
  return stream_seed(params.physics.seed,
                     static_cast<std::uint64_t>(stream) + static_cast<std::uint64_t>(leg));
}

AssemblyDraw draw_assembly(const PlantParams& params) {
  AssemblyDraw out;
  const GeometryTolerances& tol = params.physics.geometry_tolerance;
  const ToleranceDraw& how = params.physics.geometry_draw;
  Rng rng(plant_stream_seed(params, PlantStream::geometry));
  GeometryErrors& e = out.geometry_errors;
  for (LegErrors& leg : e.legs) {
    for (int k = 0; k < 3; ++k) leg.lower_hinge_offset_m[k] = draw(rng, tol.hinge_position_m, how);
    for (int k = 0; k < 3; ++k) leg.upper_hinge_offset_m[k] = draw(rng, tol.hinge_position_m, how);
    for (int k = 0; k < 2; ++k) leg.lower_axis_tilt_rad[k] = draw(rng, tol.axis_tilt_rad, how);
    for (int k = 0; k < 2; ++k) leg.upper_axis_tilt_rad[k] = draw(rng, tol.axis_tilt_rad, how);
    leg.lower_link_error_m = draw(rng, tol.link_length_m, how);
    leg.upper_link_error_m = draw(rng, tol.link_length_m, how);
  }
  e.lower_hinge_radius_error_m = draw(rng, tol.hinge_radius_m, how);
  e.upper_hinge_radius_error_m = draw(rng, tol.hinge_radius_m, how);
  for (int k = 0; k < 2; ++k) e.boresight_offset_rad[k] = draw(rng, tol.boresight_offset_rad, how);

  const SensorParams& s = params.sensors;
  Rng zero_rng(plant_stream_seed(params, PlantStream::zero_offsets));
  for (std::size_t i = 0; i < 3; ++i) {
    out.upper_zero_offset_rad[i] = draw(zero_rng, s.upper_zero_tolerance_rad, s.zero_offset_draw);
    out.motor_zero_offset_motor_rad[i] =
        draw(zero_rng, s.homing_tolerance_joint_rad, s.zero_offset_draw) *
        params.drives[i].gear_ratio;
  }

  // Each stream always draws the same numbers, whatever the settings, so that none of them moves
  // another's.
  Rng phase_rng(plant_stream_seed(params, PlantStream::encoder_phases));
  for (std::size_t i = 0; i < 3; ++i) {
    const double eccentricity = phase_rng.uniform(0.0, kTwoPi);
    const double second = phase_rng.uniform(0.0, kTwoPi);
    if (s.draw_encoder_phases) {
      out.eccentricity_phase_rad[i] = eccentricity;
      out.second_harmonic_phase_rad[i] = second;
    }
  }
  const JointClearanceParams& c = params.physics.joint_clearance;
  Rng clearance_rng(plant_stream_seed(params, PlantStream::joint_clearance));
  for (double& clearance : out.joint_clearance_m) {
    clearance = std::abs(draw(clearance_rng, c.tolerance_m, c.draw));
  }
  Rng mounting_rng(plant_stream_seed(params, PlantStream::encoder_mounting));
  for (std::size_t i = 0; i < 3; ++i) {
    out.mounting_offset_m[i] =
        std::abs(draw(mounting_rng, s.mounting_offset_tolerance_m, s.mounting_draw));
    out.mounting_offset_phase_rad[i] = mounting_rng.uniform(0.0, kTwoPi);
    out.mounting_tilt_rad[i] =
        std::abs(draw(mounting_rng, s.mounting_tilt_tolerance_rad, s.mounting_draw));
    out.mounting_tilt_phase_rad[i] = mounting_rng.uniform(0.0, kTwoPi);
  }
  return out;
}

MechanismGeometry assembled_geometry(const GeometryConfig& base, const AssemblyDraw& draw) {
  GeometryErrors e = base.errors;
  const GeometryErrors& d = draw.geometry_errors;
  for (std::size_t i = 0; i < e.legs.size(); ++i) {
    LegErrors& leg = e.legs[i];
    const LegErrors& dl = d.legs[i];
    leg.lower_hinge_offset_m += dl.lower_hinge_offset_m;
    leg.upper_hinge_offset_m += dl.upper_hinge_offset_m;
    leg.lower_axis_tilt_rad += dl.lower_axis_tilt_rad;
    leg.upper_axis_tilt_rad += dl.upper_axis_tilt_rad;
    leg.lower_link_error_m += dl.lower_link_error_m;
    leg.upper_link_error_m += dl.upper_link_error_m;
  }
  e.lower_hinge_radius_error_m += d.lower_hinge_radius_error_m;
  e.upper_hinge_radius_error_m += d.upper_hinge_radius_error_m;
  e.boresight_offset_rad += d.boresight_offset_rad;
  return MechanismGeometry::with_errors(e, base.hinge_radius_m, base.link_length_m);
}

PlantParams with_drawn_offsets(const PlantParams& params, const AssemblyDraw& draw) {
  PlantParams out = params;
  for (std::size_t i = 0; i < 3; ++i) {
    UpperEncoderParams& e = out.sensors.upper[i];
    e.zero_offset_rad += draw.upper_zero_offset_rad[i];
    out.sensors.motor[i].zero_offset_motor_rad += draw.motor_zero_offset_motor_rad[i];
    e.eccentricity_phase_rad += draw.eccentricity_phase_rad[i];
    e.second_harmonic_phase_rad += draw.second_harmonic_phase_rad[i];
    if (draw.mounting_offset_m[i] > 0.0) {
      add_polar(e.mounting_offset_m, e.mounting_offset_phase_rad, draw.mounting_offset_m[i],
                draw.mounting_offset_phase_rad[i]);
    }
    if (draw.mounting_tilt_rad[i] > 0.0) {
      add_polar(e.mounting_tilt_rad, e.mounting_tilt_phase_rad, draw.mounting_tilt_rad[i],
                draw.mounting_tilt_phase_rad[i]);
    }
    out.physics.joint_clearance.radial_m[i] += draw.joint_clearance_m[i];
  }
  return out;
}

}  // namespace zenith::plant
