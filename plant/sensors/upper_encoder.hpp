// Model of one upper-joint absolute encoder (CiA 406, single-turn): what position value (0x6004)
// it puts into its TPDO when it transmits at t.
//
//   t_sample = t - (latency + jitter + added_latency),  jitter uniform in [-latency_jitter,
//              +latency_jitter], the total clamped to >= 0
//   beta     = true upper joint angle at t_sample, from the JointHistory the physics fills
//   measured = beta + zero_offset + eccentricity sin(beta + eccentricity_phase)
//              + N(0, noise_sigma) + N(0, fault extra sigma) + fault jump
//   counts   = floor(measured / 2 pi * 2^bits) mod 2^bits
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
};

/// Single-turn count of an angle: floor(angle / 2 pi * counts_per_rev) mod counts_per_rev.
std::uint32_t single_turn_counts(double angle_rad, std::uint32_t counts_per_rev) noexcept;

}  // namespace zenith::plant
