// Model of one upper-joint absolute encoder (CiA 406, single-turn): what position value (0x6004)
// it puts into its TPDO when it transmits at t.
//
//   t_sample = t - (latency + jitter + added_latency),  jitter uniform in [-latency_jitter,
//              +latency_jitter], the total clamped to >= 0
//   beta     = true upper joint angle at t_sample, from the JointHistory the physics fills
//   measured = beta + zero_offset + e1 sin(beta + phi1) + e2 sin(2 beta + phi2)
//              + (offset / coupling_radius) sin(beta + phi_offset)
//              + (tilt^2 / 4) sin(2 (beta + phi_tilt))
//              + N(0, noise_sigma) + N(0, fault extra sigma) + fault jump
//   counts   = floor(measured / 2 pi * 2^bits) mod 2^bits
//
// e1, phi1 (eccentricity) and e2, phi2 (its second harmonic: an elliptic or tilted code disc) are
// the encoder's own. The mounting terms are how it is coupled to its joint:
//   - a radial offset of its shaft from the joint's axis, taken up by a coupling that drives it
//     at coupling_radius: the driver, seen from the encoder's axis, leads and lags by
//     offset / radius once per revolution (first order);
//   - an angular misalignment (tilt) through the coupling's flexing point, a Hooke's joint to
//     first order: tan(out) = tan(in) / cos(tilt), twice per revolution with amplitude tilt^2 / 4.
// The two harmonics of each kind add into one sine and one cosine per harmonic, computed once.
//
// The quantiser truncates, as an optical code disc does: with no noise a count c means beta in
// [c, c + 1) LSB, so the mean error of c * LSB is -LSB / 2 (c + 1/2 is the unbiased estimate).
// Every call draws the same random numbers whatever the faults (jitter, noise, burst noise), so a
// fault does not shift the random streams of the rest of the run. The encoder's clock drift is
// the CANopen node's business (its cyclic timer); clock_drift_ppm is carried here for it.
#pragma once

#include <cstdint>

#include "plant/sensors/deterministic_random.hpp"
#include "plant/sensors/joint_history.hpp"

namespace zenith::plant {

struct UpperEncoderParams {
  int resolution_bits = 16;                  ///< single-turn resolution, 12..19
  double zero_offset_rad = 0.0;              ///< added to beta (mounting / preset residual)
  double noise_sigma_rad = 2.9e-5;           ///< white noise per sample (0.3 LSB at 16 bit)
  double eccentricity_rad = 1.75e-4;         ///< once-per-revolution error amplitude (0.01 deg)
  double eccentricity_phase_rad = 0.0;       ///< phase of that error
  double second_harmonic_rad = 5e-5;         ///< twice-per-revolution error amplitude
  double second_harmonic_phase_rad = 0.0;    ///< phase of that error
  double mounting_offset_m = 0.0;            ///< shaft's radial offset from the joint's axis
  double mounting_offset_phase_rad = 0.0;    ///< direction of that offset
  double mounting_tilt_rad = 0.0;            ///< shaft's angular misalignment to the joint's axis
  double mounting_tilt_phase_rad = 0.0;      ///< direction of that tilt
  double coupling_radius_m = 0.03;           ///< where the coupling drives the encoder's shaft
  std::int64_t latency_ns = 500'000;         ///< sampling to transmission
  std::int64_t latency_jitter_ns = 100'000;  ///< uniform +-, per transmission
  double clock_drift_ppm = 0.0;              ///< for the CANopen node's cyclic timer, not used here
};

/// Range checks; throws std::invalid_argument naming the field ("UpperEncoderParams.<field>: ...").
void validate(const UpperEncoderParams& params);

/// Fault-timeline hooks; all off by default.
struct UpperEncoderFaults {
  bool stuck = false;                  ///< repeat the last transmitted value
  double extra_noise_sigma_rad = 0.0;  ///< noise burst
  double jump_rad = 0.0;               ///< step offset
  std::int64_t added_latency_ns = 0;   ///< extra sampling-to-transmission delay
};

/// What one transmission carried, and from what (diagnostics, truth, tests).
struct EncoderReading {
  std::int64_t transmit_ns = 0;
  std::int64_t sample_ns = 0;
  double true_rad = 0.0;      ///< beta at sample_ns
  double measured_rad = 0.0;  ///< before quantisation (not wrapped)
  std::uint32_t counts = 0;
  bool stuck = false;  ///< this value repeated the previous one because of the stuck fault
};

class UpperEncoder {
 public:
  /// `history` must outlive the encoder (the physics owns it). Throws std::invalid_argument for
  /// out-of-range parameters or leg.
  UpperEncoder(const UpperEncoderParams& params, const JointHistory& history, int leg,
               std::uint64_t seed);

  /// The position value transmitted at transmit_ns. Never throws, never allocates. Calls must come
  /// in non-decreasing time for the latency to mean anything (the history only goes back so far).
  std::uint32_t position_counts(std::int64_t transmit_ns) noexcept;

  void set_faults(const UpperEncoderFaults& faults) noexcept { faults_ = faults; }
  const UpperEncoderFaults& faults() const noexcept { return faults_; }

  const EncoderReading& last_reading() const noexcept { return last_; }
  const UpperEncoderParams& params() const noexcept { return params_; }
  std::uint32_t counts_per_rev() const noexcept { return counts_per_rev_; }
  /// Every periodic error at beta: the encoder's own harmonics and its mounting's.
  double periodic_error_rad(double beta_rad) const noexcept;
  double lsb_rad() const noexcept { return lsb_rad_; }
  int leg() const noexcept { return leg_; }

 private:
  UpperEncoderParams params_;
  const JointHistory* history_;
  int leg_;
  Rng rng_;
  UpperEncoderFaults faults_{};
  EncoderReading last_{};
  bool has_transmitted_ = false;
  std::uint32_t counts_per_rev_;
  double lsb_rad_;
  // periodic error = s1 sin b + c1 cos b + s2 sin 2b + c2 cos 2b
  double s1_ = 0.0, c1_ = 0.0, s2_ = 0.0, c2_ = 0.0;
};

/// Single-turn count of an angle: floor(angle / 2 pi * counts_per_rev) mod counts_per_rev.
std::uint32_t single_turn_counts(double angle_rad, std::uint32_t counts_per_rev) noexcept;

}  // namespace zenith::plant
