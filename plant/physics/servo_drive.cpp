// CSP servo drive: interpolation, cascaded loops on the motor encoder, power-stage modes, faults
// (see the header).
#include "plant/physics/servo_drive.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

namespace zenith::plant {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Semi-implicit Euler is stable to omega h = 2; keep well inside for accuracy.
constexpr double kMaxModeTimesStep = 0.6;
// Discrete velocity loop on the motor inertia alone (what it sees above the gear's resonance):
// stable up to Kv h / J = 2 without delay; 1 keeps it well damped.
constexpr double kMaxVelocityGainTimesStep = 1.0;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

}  // namespace

double position_loop_magnitude(const LoopDesign& d, double kp, double w) noexcept {
  using C = std::complex<double>;
  const C s(0.0, w);
  const C controller = d.kv * (1.0 + d.wi / s);
  const C filter = d.wf / (s + d.wf);
  const C velocity_loop =
      (controller + d.torque_ff * d.inertia * s) / (d.inertia * s + controller * filter);
  return std::abs(kp * velocity_loop / (s + kp * velocity_loop));
}

double position_gain_for_bandwidth(const LoopDesign& d, double bandwidth_hz) noexcept {
  // |T| at the bandwidth grows with Kp; bisect (on a log scale) for 1/sqrt(2).
  const double w = kTwoPi * bandwidth_hz;
  double lo = 0.05 * w;
  double hi = 5.0 * w;
  for (int k = 0; k < 60; ++k) {
    const double mid = std::sqrt(lo * hi);
    const double m = position_loop_magnitude(d, mid, w);
    (m < std::numbers::sqrt2 / 2.0 ? lo : hi) = mid;
  }
  return std::sqrt(lo * hi);
}

ServoDrive::ServoDrive(const DriveParams& params, const MotorEncoderParams& encoder,
                       double load_inertia_kg_m2, double initial_joint_rad, std::int64_t step_ns,
                       int substeps)
    : p_(params),
      encoder_(encoder),
      train_(params, load_inertia_kg_m2, initial_joint_rad),
      interpolator_(params.nominal_sync_period_ns),
      step_ns_(step_ns),
      substeps_(substeps),
      h_s_(0.0),
      kp_(0.0),
      kv_(0.0),
      wi_(0.0),
      filter_alpha_(1.0) {
  validate(params);
  require(step_ns > 0 && substeps >= 1 && step_ns % substeps == 0,
          "physics step_ns must be positive and a multiple of substeps");
  h_s_ = static_cast<double>(step_ns / substeps) * 1e-9;
  require(p_.velocity_filter_hz * h_s_ <= 0.5,
          "DriveParams.velocity_filter_hz: must be below half the loop rate");
  const double inertia = train_.motor_inertia_joint_kg_m2() + train_.load_inertia_kg_m2();
  kv_ = kTwoPi * p_.velocity_bandwidth_hz * inertia;
  wi_ = kTwoPi * p_.velocity_bandwidth_hz * p_.velocity_integral_ratio;
  tuned_inertia_ = inertia;
  kp_ = position_gain_for_bandwidth(
      {kv_, wi_, inertia, kTwoPi * p_.velocity_filter_hz, p_.torque_feedforward},
      p_.position_bandwidth_hz);
  filter_alpha_ = 1.0 - std::exp(-kTwoPi * p_.velocity_filter_hz * h_s_);

  const double mode_h = train_.highest_mode_rad_s() * h_s_;
  require(mode_h <= kMaxModeTimesStep,
          fmt::format("the drive train's stiffest mode ({:.0f} rad/s) needs a substep of at most "
                      "{:.1f} us; raise substeps (now {} of {} ns)",
                      train_.highest_mode_rad_s(),
                      kMaxModeTimesStep / train_.highest_mode_rad_s() * 1e6, substeps, step_ns));
  const double loop_h =
      kv_ / (train_.rigid() ? inertia : train_.motor_inertia_joint_kg_m2()) * h_s_;
  require(
      loop_h <= kMaxVelocityGainTimesStep,
      fmt::format("the velocity loop (Kv {:.0f} N m s/rad on a motor inertia of {:.3f} kg m^2 "
                  "joint side) is too fast for a {:.1f} us loop period; raise substeps or lower "
                  "velocity_bandwidth_hz",
                  kv_, train_.motor_inertia_joint_kg_m2(), h_s_ * 1e6));
  train_.set_substep(h_s_);
  inv_ratio_ = 1.0 / p_.gear_ratio;
  inv_h_ = 1.0 / h_s_;
  speed_limit_ = p_.max_motor_speed_rad_s * inv_ratio_;
  dv_max_ = p_.max_acceleration_rad_s2 * h_s_;
  ki_h_ = kv_ * wi_ * h_s_;
  torque_ff_per_dv_ = p_.torque_feedforward * tuned_inertia_ / h_s_;
  torque_limit_ = p_.gear_ratio * p_.max_motor_torque_Nm;
  qs_dv_ = p_.quick_stop_decel_rad_s2 * h_s_;
  position_lsb_ = encoder_.lsb_rad() * inv_ratio_;
  substep_ns_ = step_ns / substeps;
  settle(initial_joint_rad, 0.0);
}

void ServoDrive::settle(double joint_rad, double external_torque_Nm) noexcept {
  train_.settle(joint_rad, external_torque_Nm);
  external_torque_ = external_torque_Nm;
  counts_ = encoder_.counts(train_.motor_rad() * p_.gear_ratio);
  position_rad_ = static_cast<double>(counts_) * encoder_.lsb_rad() / p_.gear_ratio;
  velocity_rad_s_ = 0.0;
  mode_ = Mode::disabled;
  enter(Mode::disabled, time_ns_);
}

void ServoDrive::set_demand(const DriveDemand& demand) noexcept {
  const bool new_target = demand.target_count != demand_.target_count;
  demand_ = demand;
  // The power-stage change takes effect now, before the target that came with it is queued.
  const Mode wanted =
      !demand.enabled ? Mode::disabled : (demand.quick_stop ? Mode::quick_stop : Mode::enabled);
  if (wanted != mode_) enter(wanted, time_ns_);
  if (new_target && mode_ == Mode::enabled) {
    interpolator_.push(demand.target_joint_rad, demand.target_sync_ns);
  }
}

void ServoDrive::enter(Mode mode, std::int64_t t_ns) noexcept {
  const Mode previous = mode_;
  mode_ = mode;
  switch (mode) {
    case Mode::disabled:
      integral_Nm_ = 0.0;
      v_cmd_ = 0.0;
      demand_rad_ = position_rad_;
      break;
    case Mode::enabled:
      // The demand starts where the drive stands (or where the quick stop left it).
      interpolator_.reset(previous == Mode::quick_stop ? qs_position_rad_ : position_rad_, t_ns);
      if (previous == Mode::disabled) {
        integral_Nm_ = 0.0;
        v_cmd_ = 0.0;
      }
      break;
    case Mode::quick_stop:
      qs_position_rad_ = previous == Mode::enabled ? demand_rad_ : position_rad_;
      qs_velocity_rad_s_ = previous == Mode::enabled ? velocity_rad_s_ : 0.0;
      break;
  }
  still_ns_ = 0;
}

void ServoDrive::read_encoder() noexcept {
  counts_ = encoder_.counts(train_.motor_rad() * p_.gear_ratio);
  const double position = static_cast<double>(counts_) * position_lsb_;
  const double raw_velocity = (position - position_rad_) * inv_h_;
  velocity_rad_s_ += filter_alpha_ * (raw_velocity - velocity_rad_s_);
  position_rad_ = position;
}

void ServoDrive::substep(std::int64_t t_ns) noexcept {
  const double h = h_s_;
  read_encoder();

  double v_demand = 0.0;
  bool ramp_done = true;
  switch (mode_) {
    case Mode::disabled:
      demand_rad_ = position_rad_;
      break;
    case Mode::enabled: {
      const PositionSetpoint sp = interpolator_.at(t_ns);
      demand_rad_ = sp.position_rad;
      v_demand = sp.velocity_rad_s;
      break;
    }
    case Mode::quick_stop: {
      const double dv = qs_dv_;
      qs_velocity_rad_s_ = std::abs(qs_velocity_rad_s_) <= dv
                               ? 0.0
                               : qs_velocity_rad_s_ - std::copysign(dv, qs_velocity_rad_s_);
      qs_position_rad_ += qs_velocity_rad_s_ * h;
      demand_rad_ = qs_position_rad_;
      v_demand = qs_velocity_rad_s_;
      ramp_done = qs_velocity_rad_s_ == 0.0;
      break;
    }
  }

  torque_limited_ = speed_limited_ = false;
  torque_motor_Nm_ = 0.0;
  if (mode_ != Mode::disabled) {
    const double speed_limit = speed_limit_;
    // Position correction, limited to what the acceleration limit can brake before the target
    // (|v| <= sqrt(2 a |e|)): a rate limit alone would overshoot a large step.
    const double error_rad = demand_rad_ - faults_.added_following_error_rad - position_rad_;
    double correction = kp_ * error_rad;
    const double braking_sq = 2.0 * p_.max_acceleration_rad_s2 * std::abs(error_rad);
    if (correction * correction > braking_sq) {
      correction = std::copysign(std::sqrt(braking_sq), error_rad);
    }
    double v_cmd = correction + p_.velocity_feedforward * v_demand;
    if (std::abs(v_cmd) > speed_limit) {
      v_cmd = std::copysign(speed_limit, v_cmd);
      speed_limited_ = true;
    }
    const double v_cmd_before = v_cmd_;
    v_cmd_ = std::clamp(v_cmd, v_cmd_ - dv_max_, v_cmd_ + dv_max_);
    const double error = v_cmd_ - velocity_rad_s_;
    // Acceleration feed-forward: the torque the tuned inertia needs for the command's change.
    const double feedforward = torque_ff_per_dv_ * (v_cmd_ - v_cmd_before);
    const double torque_limit =
        faults_.stall
            ? p_.gear_ratio * std::clamp(faults_.stall_torque_Nm, 0.0, p_.max_motor_torque_Nm)
            : torque_limit_;
    const double torque = kv_ * error + integral_Nm_ + feedforward;
    double applied = torque;
    if (std::abs(torque) > torque_limit) {
      applied = std::copysign(torque_limit, torque);
      torque_limited_ = true;
      // Conditional integration: only let the integral unwind.
      if (error * torque < 0.0) integral_Nm_ += ki_h_ * error;
    } else {
      integral_Nm_ += ki_h_ * error;
    }
    torque_motor_Nm_ = applied * inv_ratio_;
  }

  train_.substep({torque_motor_Nm_, external_torque_, mode_ == Mode::disabled, faults_.jammed});

  const bool slow = std::abs(velocity_rad_s_) < p_.standstill_velocity_rad_s;
  still_ns_ = slow && ramp_done ? still_ns_ + substep_ns_ : 0;
}

void ServoDrive::step() noexcept {
  train_.begin_step();
  for (int k = 1; k <= substeps_; ++k) substep(time_ns_ + k * substep_ns_);
  time_ns_ += step_ns_;
}

DriveFeedback ServoDrive::feedback() const noexcept {
  DriveFeedback f;
  f.position_joint_rad = position_rad_;
  f.velocity_joint_rad_s = velocity_rad_s_;
  f.following_error_rad = mode_ == Mode::disabled ? 0.0 : demand_rad_ - position_rad_;
  f.torque_motor_Nm = torque_motor_Nm_;
  f.motor_counts = counts_;
  f.standstill = still_ns_ >= p_.standstill_window_ns;
  f.at_hard_stop = train_.hard_stop() != 0;
  f.at_limit = f.at_hard_stop || torque_limited_ || speed_limited_;
  return f;
}

DriveTruth ServoDrive::truth() const noexcept {
  DriveTruth t;
  t.joint_rad = train_.joint_rad();
  t.joint_velocity_rad_s = train_.joint_rad_s();
  t.motor_joint_rad = train_.motor_rad();
  t.target_joint_rad = interpolator_.latched_target_rad();
  t.demand_joint_rad = demand_rad_;
  t.motor_torque_Nm = torque_motor_Nm_;
  t.shaft_torque_Nm = train_.shaft_torque_Nm();
  t.external_torque_Nm = external_torque_;
  t.brake_engaged = mode_ == Mode::disabled;
  t.torque_limited = torque_limited_;
  t.speed_limited = speed_limited_;
  t.hard_stop = train_.hard_stop();
  return t;
}

}  // namespace zenith::plant
