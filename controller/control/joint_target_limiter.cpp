#include "controller/control/joint_target_limiter.hpp"

#include <algorithm>
#include <cmath>

namespace zenith::ctl {

void JointTargetLimiter::reset(const JointAngles& position_rad,
                               const JointAngles& velocity_rad_s) noexcept {
  target_rad_ = position_rad;
  velocity_rad_s_ = velocity_rad_s;
}

JointLimiterFlags JointTargetLimiter::apply(const JointAngles& wanted_rad,
                                            const JointAngles& desired_velocity_rad_s,
                                            JointAngles& target_rad) noexcept {
  JointLimiterFlags flags;
  const double T = cycle_s_, a = limits_.max_accel_rad_s2, v_max = limits_.max_rate_rad_s;
  for (int j = 0; j < 3; ++j) {
    double wanted = wanted_rad[j];
    if (wanted < limits_.min_rad || wanted > limits_.max_rad) {
      wanted = std::clamp(wanted, limits_.min_rad, limits_.max_rad);
      flags.position_limited = true;
    }
    const double v_desired = desired_velocity_rad_s[j];
    // Gap left if the target moved on at the desired velocity.
    const double gap = wanted - (target_rad_[j] + v_desired * T);
    const double distance = std::abs(gap);
    const double v_stop = a * T * (std::sqrt(0.25 + 2.0 * distance / (a * T * T)) - 0.5);
    double catch_up = distance / T;
    bool limited = false;
    if (catch_up > v_stop) {
      catch_up = v_stop;
      limited = flags.accel_limited = true;
    }
    double v = v_desired + std::copysign(catch_up, gap);
    const double v_previous = velocity_rad_s_[j];
    if (v > v_previous + a * T || v < v_previous - a * T) {
      v = std::clamp(v, v_previous - a * T, v_previous + a * T);
      limited = flags.accel_limited = true;
    }
    if (std::abs(v) > v_max) {
      v = std::clamp(v, -v_max, v_max);
      limited = flags.rate_limited = true;
    }
    // Unlimited, the target is the wanted one exactly (not to rounding): no spurious steps.
    double next = limited ? target_rad_[j] + v * T : wanted;
    if (next < limits_.min_rad || next > limits_.max_rad) {
      next = std::clamp(next, limits_.min_rad, limits_.max_rad);
      v = (next - target_rad_[j]) / T;
      flags.position_limited = true;
    }
    velocity_rad_s_[j] = v;
    target_rad_[j] = next;
  }
  target_rad = target_rad_;
  return flags;
}

}  // namespace zenith::ctl
