// The random part of building one plant: the geometry errors, the encoder zero offsets, the
// upper encoders' harmonic phases and mounting misalignments and the middle joints' clearances,
// drawn from the tolerances and the seed (PlantParams), added to whatever was given explicitly
// (the `geometry:` section, the encoders' zero_offset, phase and mounting fields, the joints'
// radial_m). Deterministic: the same params give the same draw on any machine.
#pragma once

#include <array>

#include "plant/kinematics/geometry_file.hpp"
#include "plant/kinematics/mechanism_geometry.hpp"
#include "plant/physics/plant_params.hpp"

namespace zenith::plant {

class Rng;

/// Random streams of one plant seed (stream_seed(seed, id)). A new stream takes a new id, so that
/// the existing ones do not change.
enum class PlantStream : std::uint64_t {
  geometry = 1,
  zero_offsets = 2,
  wind = 3,
  site = 4,              ///< heading and levelling errors (site_draw.hpp)
  encoder_phases = 5,    ///< per upper encoder: eccentricity phase, second-harmonic phase
  joint_clearance = 6,   ///< per middle joint: radial clearance
  encoder_mounting = 7,  ///< per upper encoder: radial offset, its direction, tilt, its direction
  receiver = 8,          ///< the tracking receiver's scintillation and detector noise
  upper_encoder_0 = 16,  ///< + leg
};

std::uint64_t plant_stream_seed(const PlantParams& params, PlantStream stream,
                                int leg = 0) noexcept;

/// One error within a tolerance: |error| uniform in [min, max] x tolerance, random sign. Always
/// two numbers from `rng`, so that the sequence does not depend on the tolerances.
double draw_error(Rng& rng, double tolerance, const ToleranceDraw& how) noexcept;

/// Everything drawn; each is added to the explicit values (with_drawn_offsets, assembled_geometry).
struct AssemblyDraw {
  GeometryErrors geometry_errors;
  std::array<double, 3> upper_zero_offset_rad{};
  std::array<double, 3> motor_zero_offset_motor_rad{};  ///< joint draw x ratio
  std::array<double, 3> eccentricity_phase_rad{};       ///< 0 unless draw_encoder_phases
  std::array<double, 3> second_harmonic_phase_rad{};
  std::array<double, 3> joint_clearance_m{};  ///< radial, >= 0
  std::array<double, 3> mounting_offset_m{};  ///< >= 0, in the direction of its phase
  std::array<double, 3> mounting_offset_phase_rad{};
  std::array<double, 3> mounting_tilt_rad{};  ///< >= 0, in the direction of its phase
  std::array<double, 3> mounting_tilt_phase_rad{};
};

AssemblyDraw draw_assembly(const PlantParams& params);

/// base's errors + draw's, on base's nominal dimensions. Throws std::invalid_argument.
MechanismGeometry assembled_geometry(const GeometryConfig& base, const AssemblyDraw& draw);

/// params with the drawn zero offsets, phases, mounting misalignments and clearances added to the
/// explicit ones (misalignments as vectors: magnitude along their direction).
PlantParams with_drawn_offsets(const PlantParams& params, const AssemblyDraw& draw);

}  // namespace zenith::plant
