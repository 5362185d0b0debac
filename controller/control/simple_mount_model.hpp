// An in-process stand-in for the plant, for closed-loop tests and tuning of the control law (the
// real plant emulator sits behind CANopen; this sits behind the same numbers, in process).
//
// Per leg:
//   drive     CSP position loop on the motor side, second order with bandwidth ω_n and damping ζ,
//             following the target interpolated linearly over the SYNC period, with the
//             interpolated target's rate fed forward (fraction k_ff):
//               ẍ = ω_n²(r − x) + 2ζω_n(k_ff ṙ − ẋ).
//             A target set during cycle k is latched at SYNC k+1 and reached at SYNC k+2.
//   gear      backlash b between the motor side and the joint (play operator: the joint stays
//             put until the motor side takes up the gap), plus a drive-side zero offset:
//               α_joint = play_b(x) + drive_zero_offset.
//             The drive reports x (position actual); the offset and backlash are invisible to it.
//   upper     ideal mirror-symmetric mount (β = α_joint, the controller kinematics), plus a
//             per-leg β offset to emulate an error the estimator cannot see; sampled on each
//             encoder's own drifting 10 ms clock, delivered `beta_latency_ns` later, quantised to
//             `beta_resolution_bits` and decoded at the centre of the count.
//   truth     estimate_pointing(α_joint): the pose of the ideal mount at the true joint angles.
// Deterministic: the same parameters and calls give the same numbers. Nothing allocates after
// construction.
#pragma once

#include <array>
#include <cstdint>
#include <random>

#include "controller/control/beta_samples.hpp"
#include "controller/kinematics/boresight.hpp"
#include "controller/kinematics/mount_geometry.hpp"

namespace zenith::ctl {

struct DriveModelParams {
  double bandwidth_hz = 20.0;         ///< ω_n / 2π of the position loop
  double damping = 1.0;               ///< ζ
  double velocity_feedforward = 1.0;  ///< k_ff: 1 for a CSP drive with velocity feedforward
  double backlash_rad = deg_to_rad(2.5 / 60.0);  ///< full gap between the flanks
};

struct SimpleMountModelParams {
  MountGeometry geometry = kDefaultMountGeometry;
  DriveModelParams drive{};
  JointAngles drive_zero_offset_rad{};  ///< α_joint − what the drive believes (drive side)
  JointAngles beta_offset_rad{};        ///< β reading − α_joint (upper side)
  int beta_resolution_bits = 16;        ///< 0: no quantisation
  double beta_noise_rad = 0.0;          ///< white, per sample, before quantisation
  std::int64_t beta_period_ns = 10'000'000;
  std::array<std::int64_t, 3> beta_phase_ns{1'300'000, 4'700'000, 8'100'000};
  std::array<double, 3> beta_clock_drift_ppm{0.0, 0.0, 0.0};
  std::int64_t beta_latency_ns = 600'000;  ///< sample to receive timestamp
  std::int64_t cycle_ns = 10'000'000;      ///< SYNC period (interpolation time)
  std::int64_t substep_ns = 1'000'000;     ///< integration step (RK4)
  std::uint64_t seed = 1;
};

/// What the controller reads at a SYNC.
struct MountReadings {
  std::int64_t sync_ns = 0;
  JointAngles alpha_actual_rad{};  ///< drive position actual
  BetaSamples beta{};              ///< newest received sample of each encoder
};

class SimpleMountModel {
 public:
  /// Throws std::invalid_argument for non-positive periods or bandwidth.
  explicit SimpleMountModel(const SimpleMountModelParams& params);

  /// At rest at bus time t with the drives at `drive_rad` and the joints centred in the backlash.
  void reset(const JointAngles& drive_rad, std::int64_t t_ns) noexcept;

  /// Advances to the SYNC at t (> now), latches the target set since the last SYNC, and returns
  /// what the controller receives for this cycle.
  MountReadings sync(std::int64_t t_ns) noexcept;

  /// The drive targets of this cycle (the RPDO); latched at the next SYNC.
  void set_targets(const JointAngles& target_rad) noexcept { pending_target_rad_ = target_rad; }

  /// Changes the drive-side zero offsets on the fly (a disturbance step for tests).
  void set_drive_zero_offset_rad(const JointAngles& offset_rad) noexcept {
    params_.drive_zero_offset_rad = offset_rad;
  }

  std::int64_t now_ns() const noexcept { return t_ns_; }
  const JointAngles& drive_rad() const noexcept { return drive_rad_; }
  JointAngles joint_rad() const noexcept;
  /// True boresight at now_ns().
  Vec3 true_boresight() const noexcept;
  const SimpleMountModelParams& params() const noexcept { return params_; }

 private:
  void integrate(std::int64_t h_ns) noexcept;
  void take_sample(int leg) noexcept;
  std::int64_t sample_time_ns(int leg, std::int64_t index) const noexcept;

  SimpleMountModelParams params_;
  double omega_rad_s_;
  double lsb_rad_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_;

  std::int64_t t_ns_ = 0;
  JointAngles drive_rad_{};
  JointAngles drive_rate_rad_s_{};
  JointAngles play_rad_{};  ///< joint side of the gear, before the zero offset
  // Interpolation segment of the drives: from segment_from to segment_to over one cycle.
  JointAngles segment_from_rad_{};
  JointAngles segment_to_rad_{};
  std::int64_t segment_start_ns_ = 0;
  JointAngles pending_target_rad_{};

  std::array<std::int64_t, 3> next_sample_index_{};
  std::array<BetaSample, 3> in_flight_{};  ///< sampled, not yet received
  std::array<BetaSample, 3> delivered_{};  ///< newest received
};

}  // namespace zenith::ctl
