// One lower-joint servo drive in CSP mode: the CSP interpolator, the drive's cascaded loops
// (P position loop with velocity feed-forward, PI velocity loop, torque limit) closed on the
// MOTOR encoder, and the drive train mechanics (gear_train.hpp). The loops run at the substep
// rate (step / substeps; 4 kHz by default, typical of a drive's velocity loop).
//
// Tuning: the drive is tuned for its rigid-body load (motor + joint side inertia J): Kv = 2 pi
// f_vel J, wi = 2 pi f_vel integral_ratio, and Kp such that the rigid-body position loop (PI
// velocity loop with its velocity filter and acceleration feed-forward, no velocity
// feed-forward) is 3 dB down at position_bandwidth_hz (position_gain_for_bandwidth). With
// compliance the load adds its resonance at about sqrt(k / J_joint) on top.
//
// Per substep, in this order: read the motor encoder (quantised), filter its velocity; the
// position demand (interpolator, or the quick-stop ramp); the loops:
//   e     = demand - added_following_error - position
//   v_cmd = sign(e) min(Kp |e|, sqrt(2 a_max |e|)) + ff v_demand, clamped to the speed limit and
//           rate-limited to the acceleration limit (the square-root branch brakes a large step
//           at a_max instead of overshooting it; small errors see the linear loop)
//   tau   = Kv (v_cmd - v) + Kv wi int(v_cmd - v) + ff_a J dv_cmd/dt, clamped to the torque
//           limit (the stall fault's small value while it lasts); the integral stops while
//           clamped (anti-windup). The acceleration feed-forward (ff_a, 1 by default) lets the
//           velocity loop follow the rate-limited command without lag, so the joint's
//           acceleration and speed stay at their limits instead of overshooting them.
// then the mechanics under that torque and the joint's external torque.
//
// Power stage (DriveDemand): disabled = no torque, holding brake on the motor shaft, the demand
// follows the position (no jump on enable); enabled = loops active, targets interpolated; quick
// stop = the demand ramps the velocity down at quick_stop_decel from the measured velocity, then
// holds; standstill is reported once the ramp is done and the speed stayed below the threshold
// for the window. Never allocates or throws after construction.
#pragma once

#include <cstdint>

#include "plant/physics/csp_interpolator.hpp"
#include "plant/physics/drive_params.hpp"
#include "plant/physics/gear_train.hpp"
#include "plant/sensors/motor_encoder.hpp"

namespace zenith::plant {

/// The rigid-body loop model the drive is tuned with.
struct LoopDesign {
  double kv;         ///< velocity gain, N m s/rad
  double wi;         ///< PI corner, rad/s
  double inertia;    ///< J, kg m^2
  double wf;         ///< velocity filter corner, rad/s
  double torque_ff;  ///< acceleration feed-forward gain
};
/// |T(jw)| of the rigid-body position loop: T = Kp Gv / (s + Kp Gv),
/// Gv = (C + ff J s) / (J s + C F), C = Kv (1 + wi / s), F = wf / (s + wf) the velocity filter.
double position_loop_magnitude(const LoopDesign& design, double kp, double w) noexcept;
/// The Kp that puts |T| = 1/sqrt(2) at bandwidth_hz.
double position_gain_for_bandwidth(const LoopDesign& design, double bandwidth_hz) noexcept;

class ServoDrive {
 public:
  /// load_inertia_kg_m2: all joint-side inertia (the drive is tuned for it, rigid). Throws
  /// std::invalid_argument for bad parameters, including a substep too long for the train's
  /// stiffest mode or the velocity loop.
  ServoDrive(const DriveParams& params, const MotorEncoderParams& encoder,
             double load_inertia_kg_m2, double initial_joint_rad, std::int64_t step_ns,
             int substeps);

  /// Starts at rest at joint_rad, in equilibrium under external_torque_Nm, disabled.
  void settle(double joint_rad, double external_torque_Nm) noexcept;

  /// Takes the power-stage state at once (at time_ns()) and queues a new target (a changed
  /// target_count) while enabled.
  void set_demand(const DriveDemand& demand) noexcept;
  void set_faults(const DriveFaults& faults) noexcept { faults_ = faults; }
  /// Gravity + wind on the joint (+ along alpha), held over the next step.
  void set_external_torque(double joint_Nm) noexcept { external_torque_ = joint_Nm; }

  /// Advances one physics step (time_ns() += step_ns).
  void step() noexcept;

  std::int64_t time_ns() const noexcept { return time_ns_; }
  DriveFeedback feedback() const noexcept;
  DriveTruth truth() const noexcept;
  const DriveFaults& faults() const noexcept { return faults_; }
  const GearTrain& train() const noexcept { return train_; }
  const DriveParams& params() const noexcept { return p_; }

  /// Loop gains in use (joint side): Kp 1/s, Kv N m s/rad, wi rad/s.
  double kp_per_s() const noexcept { return kp_; }
  double kv_Nm_s_rad() const noexcept { return kv_; }
  double integral_rad_s() const noexcept { return wi_; }

 private:
  enum class Mode : std::uint8_t { disabled, enabled, quick_stop };
  void substep(std::int64_t t_ns) noexcept;
  void enter(Mode mode, std::int64_t t_ns) noexcept;
  void read_encoder() noexcept;

  DriveParams p_;
  MotorEncoder encoder_;
  GearTrain train_;
  CspInterpolator interpolator_;
  std::int64_t step_ns_;
  int substeps_;
  double h_s_;
  double kp_, kv_, wi_, filter_alpha_;
  // Per-substep constants.
  double tuned_inertia_ = 0.0, torque_ff_per_dv_ = 0.0;
  double inv_ratio_ = 1.0, inv_h_ = 0.0, speed_limit_ = 0.0, dv_max_ = 0.0, ki_h_ = 0.0;
  double torque_limit_ = 0.0, qs_dv_ = 0.0, position_lsb_ = 0.0;
  std::int64_t substep_ns_ = 0;

  DriveDemand demand_{};
  DriveFaults faults_{};
  double external_torque_ = 0.0;
  std::int64_t time_ns_ = 0;
  Mode mode_ = Mode::disabled;

  // Loop state.
  std::int64_t counts_ = 0;
  double position_rad_ = 0.0;  // encoder / ratio
  double velocity_rad_s_ = 0.0;
  double demand_rad_ = 0.0;
  double v_cmd_ = 0.0;
  double integral_Nm_ = 0.0;
  double torque_motor_Nm_ = 0.0;
  bool torque_limited_ = false;
  bool speed_limited_ = false;
  double qs_position_rad_ = 0.0;
  double qs_velocity_rad_s_ = 0.0;
  std::int64_t still_ns_ = 0;
};

}  // namespace zenith::plant
