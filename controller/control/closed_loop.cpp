#include "controller/control/closed_loop.hpp"

#include <algorithm>
#include <cmath>

#include "controller/kinematics/inverse_kinematics.hpp"

namespace zenith::ctl {

double TrackingStats::rms_error_rad() const noexcept {
  return cycles ? std::sqrt(sum_square_error_rad2 / static_cast<double>(cycles)) : 0.0;
}

double TrackingStats::rms_estimate_error_rad() const noexcept {
  return cycles ? std::sqrt(sum_square_estimate_error_rad2 / static_cast<double>(cycles)) : 0.0;
}

double TrackingStats::rms_target_accel_rad_s2() const noexcept {
  return target_accel_samples ? std::sqrt(sum_square_target_accel_rad2_s4 /
                                          static_cast<double>(target_accel_samples))
                              : 0.0;
}

void TrackingStats::add(double error_rad, double estimate_error_rad,
                        const ControlOutputs& outputs) noexcept {
  const ControlFlags& flags = outputs.flags;
  for (int j = 0; j < 3; ++j) {
    const double target = outputs.target_rad[j];
    if (cycles == 0) {
      min_target_rad_[j] = max_target_rad_[j] = target;
    } else {
      const double step = target - last_target_rad_[j];
      if (cycles > 1) {
        const double accel = (step - last_step_rad_[j]) / 1e-4;  // 10 ms cycles
        sum_square_target_accel_rad2_s4 += accel * accel;
        ++target_accel_samples;
      }
      last_step_rad_[j] = step;
      const int direction = step > 1e-9 ? 1 : (step < -1e-9 ? -1 : 0);
      if (direction != 0) {
        if (last_direction_[j] != 0 && direction != last_direction_[j]) ++target_reversals;
        last_direction_[j] = direction;
      }
      min_target_rad_[j] = std::min(min_target_rad_[j], target);
      max_target_rad_[j] = std::max(max_target_rad_[j], target);
      target_span_rad = std::max(target_span_rad, max_target_rad_[j] - min_target_rad_[j]);
    }
    last_target_rad_[j] = target;
  }
  ++cycles;
  sum_square_error_rad2 += error_rad * error_rad;
  max_error_rad = std::max(max_error_rad, error_rad);
  sum_square_estimate_error_rad2 += estimate_error_rad * estimate_error_rad;
  target_limited_cycles += flags.target_limited();
  estimate_invalid_cycles += flags.estimate_invalid;
  integrator_clamped_cycles += flags.integrator_clamped;
}

ClosedLoop::ClosedLoop(const ControlConfig& control, const SimpleMountModelParams& model,
                       const Vec3& start_boresight, std::int64_t start_ns)
    : law_(control), model_(model), cycle_ns_(control.cycle_ns), next_sync_ns_(start_ns) {
  JointAngles start{};
  solve_ik(control.geometry, control.workspace, pointing_from_boresight(start_boresight), start);
  // Run the encoders for a cycle so that every leg has a sample before the law starts.
  model_.reset(start, start_ns - 2 * cycle_ns_);
  model_.set_targets(start);
  model_.sync(start_ns - cycle_ns_);
  model_.set_targets(start);
  const MountReadings readings = model_.sync(start_ns);
  law_.reset({readings.sync_ns, readings.beta, readings.alpha_actual_rad, true});
  next_sync_ns_ = start_ns + cycle_ns_;
  outputs_.target_rad = start;
}

ValidationResult ClosedLoop::command(const Command& command) {
  return law_.command(command, AcuState::kOperational, now_ns());
}

const ControlOutputs& ClosedLoop::cycle() noexcept {
  const MountReadings readings = model_.sync(next_sync_ns_);
  ControlInputs inputs{readings.sync_ns, readings.beta, readings.alpha_actual_rad, true};
  if (faults_.beta_frozen) {
    inputs.beta = frozen_beta_;
  } else {
    frozen_beta_ = readings.beta;
  }
  for (int leg = 0; leg < 3; ++leg) {
    if (faults_.beta_invalid[leg]) inputs.beta[leg].valid = false;
  }
  law_.step(inputs, outputs_);
  model_.set_targets(outputs_.target_rad);
  const Vec3 truth = model_.true_boresight();
  last_error_rad_ = great_circle_rad(truth, outputs_.commanded.boresight);
  last_estimate_error_rad_ =
      outputs_.flags.estimate_invalid ? 0.0 : great_circle_rad(truth, outputs_.beta_estimate);
  next_sync_ns_ += cycle_ns_;
  return outputs_;
}

void ClosedLoop::run_until(std::int64_t end_ns, TrackingStats* stats,
                           std::int64_t stats_from_ns) noexcept {
  while (next_sync_ns_ <= end_ns) {
    const std::int64_t t = next_sync_ns_;
    cycle();
    if (stats != nullptr && t >= stats_from_ns) {
      stats->add(last_error_rad_, last_estimate_error_rad_, outputs_);
    }
  }
}

}  // namespace zenith::ctl
