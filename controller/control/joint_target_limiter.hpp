// Per-joint limits on the drive targets: position (joint limits), rate and acceleration.
//
// Each cycle the wanted target moves on from the last one at the desired joint velocity (the
// trajectory's, through the IK Jacobian) plus whatever catches up the remaining gap. The catch-up
// is exact when it fits the limits (the target is then the wanted one, bit for bit); otherwise
// it is bounded by the speed from which the gap can still be closed at the acceleration limit
// without overshoot, v_stop(d) = aT(√(1/4 + 2d/(aT²)) − 1/2), the discrete braking curve. The
// step is then clamped to the acceleration and rate limits. So a large jump (a new command, a
// mode switch gone wrong) becomes a time-optimal move, and tracking inside the limits is
// untouched. (The braking curve is continuous while the cycles are whole: the last cycle of a
// stop can overshoot by less than aT²/2, 2.5e-5 rad at the defaults, and comes back.)
#pragma once

#include "controller/control/control_config.hpp"
#include "controller/kinematics/conventions.hpp"

namespace zenith::ctl {

struct JointLimiterFlags {
  bool rate_limited = false;
  bool accel_limited = false;
  bool position_limited = false;
};

class JointTargetLimiter {
 public:
  JointTargetLimiter(const JointLimits& limits, double cycle_s) noexcept
      : limits_(limits), cycle_s_(cycle_s) {}

  /// Starts from a position at rest (or with a velocity).
  void reset(const JointAngles& position_rad, const JointAngles& velocity_rad_s = {}) noexcept;

  /// The next target from the wanted one and the desired joint velocity.
  JointLimiterFlags apply(const JointAngles& wanted_rad, const JointAngles& desired_velocity_rad_s,
                          JointAngles& target_rad) noexcept;

  const JointAngles& target_rad() const noexcept { return target_rad_; }
  const JointAngles& velocity_rad_s() const noexcept { return velocity_rad_s_; }

 private:
  JointLimits limits_;
  double cycle_s_;
  JointAngles target_rad_{};
  JointAngles velocity_rad_s_{};
};

}  // namespace zenith::ctl
