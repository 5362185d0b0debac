// The closed-loop scenarios of docs/control-tuning.md, shared by the tests and the tuning tool
// so that the figures in the doc and the bounds in the tests come from the same runs.
#pragma once

#include <string_view>

#include "controller/control/closed_loop.hpp"

namespace zenith::ctl {

enum class Scenario {
  kHold,            ///< hold one pointing for a minute (limit cycles show here)
  kStep,            ///< hold, then point-to 1° away (slew), then hold
  kRamp,            ///< program track along a great circle at 0.5°/s, el 30°..70°
  kPassNearZenith,  ///< LEO pass (500 km) culminating at 89.9°, from and to el 30°
  kPassZenith,      ///< the same through exactly 90°
};

std::string_view to_string(Scenario scenario) noexcept;

struct ScenarioResult {
  TrackingStats stats;         ///< over the scored window
  double peak_rate_rad_s = 0;  ///< of the reference
};

/// Runs a scenario in the given mode. The config's mode is set by a mode command at start.
ScenarioResult run_scenario(Scenario scenario, ControlMode mode, const ControlConfig& control,
                            const SimpleMountModelParams& model);

/// At rest over the workspace: `poses` poses spread over az and el (10°..90°), each reached by a
/// short slew, then held; odd poses with per-leg drive offsets. Workspace mode.
struct RestSweepResult {
  int poses = 0;
  int poses_moving = 0;  ///< targets still moving after settling (reversals or > 1e-4° span)
  std::size_t target_reversals = 0;
  double rms_error_rad = 0.0;  ///< over all poses
  double max_error_rad = 0.0;
};
RestSweepResult rest_sweep(const ControlConfig& control, const SimpleMountModelParams& model,
                           int poses);

/// The loop's linear response: no backlash, no quantisation, a small drive-offset step, at rest
/// (the rest filter on; the dead zone is turned off to see the linear loop) or while tracking a
/// 0.5°/s ramp (both off by design). Cycles to 50% and 10% of the initial error, overshoot as a
/// fraction of it.
struct LinearResponse {
  int cycles_to_half = -1;
  int cycles_to_tenth = -1;
  double overshoot = 0.0;
};
LinearResponse linear_step_response(const ControlConfig& control, bool moving);

}  // namespace zenith::ctl
