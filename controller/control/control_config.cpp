#include "controller/control/control_config.hpp"

#include <fmt/format.h>
#include <cmath>

namespace zenith::ctl {
namespace {

bool positive(double v) { return std::isfinite(v) && v > 0.0; }
bool non_negative(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

std::string validate(const ControlConfig& c) {
  if (auto error = validate(c.geometry); !error.empty()) return "geometry." + error;
  struct Check {
    const char* field;
    double value;
    bool (*ok)(double);
    const char* expected;
  };
  const Check checks[] = {
      {"joints.max_rate_rad_s", c.joints.max_rate_rad_s, positive, "> 0"},
      {"joints.max_accel_rad_s2", c.joints.max_accel_rad_s2, positive, "> 0"},
      {"slew.max_rate_rad_s", c.slew.max_rate_rad_s, positive, "> 0"},
      {"slew.max_accel_rad_s2", c.slew.max_accel_rad_s2, positive, "> 0"},
      {"track.max_rate_rad_s", c.track.max_rate_rad_s, positive, "> 0"},
      {"track.max_accel_rad_s2", c.track.max_accel_rad_s2, positive, "> 0"},
      {"gains.kp", c.gains.kp, non_negative, ">= 0"},
      {"gains.ki_1_s", c.gains.ki_1_s, non_negative, ">= 0"},
      {"gains.rest_deadzone_rad", c.gains.rest_deadzone_rad, non_negative, ">= 0"},
      {"gains.deadzone_fade_rate_rad_s", c.gains.deadzone_fade_rate_rad_s, positive, "> 0"},
      {"gains.rest_filter_s", c.gains.rest_filter_s, non_negative, ">= 0"},
      {"gains.integrator_limit_rad", c.gains.integrator_limit_rad, positive, "> 0"},
      {"gains.integrator_leak_1_s", c.gains.integrator_leak_1_s, non_negative, ">= 0"},
      {"gains.velocity_feedforward_s", c.gains.velocity_feedforward_s, non_negative, ">= 0"},
      {"gains.accel_feedforward_s2", c.gains.accel_feedforward_s2, non_negative, ">= 0"},
      {"max_plausible_error_rad", c.max_plausible_error_rad, positive, "> 0"},
      {"mode_transfer_time_s", c.mode_transfer_time_s, positive, "> 0"},
  };
  for (const Check& check : checks) {
    if (!check.ok(check.value)) {
      return fmt::format("{}: expected {}, got {}", check.field, check.expected, check.value);
    }
  }
  if (!(c.joints.min_rad < c.joints.max_rad)) {
    return fmt::format("joints.min_rad: {} must be below joints.max_rad {}", c.joints.min_rad,
                       c.joints.max_rad);
  }
  if (c.cycle_ns <= 0) return fmt::format("cycle_ns: expected > 0, got {}", c.cycle_ns);
  if (c.target_lead_ns < 0) {
    return fmt::format("target_lead_ns: expected >= 0, got {}", c.target_lead_ns);
  }
  if (c.beta_latency_ns < 0) {
    return fmt::format("beta_latency_ns: expected >= 0, got {}", c.beta_latency_ns);
  }
  if (c.max_beta_age_ns <= 0) {
    return fmt::format("max_beta_age_ns: expected > 0, got {}", c.max_beta_age_ns);
  }
  const double ki_dt = c.gains.ki_1_s * static_cast<double>(c.cycle_ns) * 1e-9;
  if (ki_dt >= 0.5) {
    return fmt::format("gains.ki_1_s: {} /s is unstable at a {} ns cycle (needs ki·T < 0.5)",
                       c.gains.ki_1_s, c.cycle_ns);
  }
  if (c.gains.kp >= 1.0) {
    return fmt::format("gains.kp: {} is unstable with the loop's delay (needs < 1)", c.gains.kp);
  }
  if (c.max_track_points < 2) return "max_track_points: expected >= 2";
  return {};
}

}  // namespace zenith::ctl
