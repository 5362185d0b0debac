// Point-to motion: from one boresight to another along the great circle, with a trapezoidal
// angle profile (constant acceleration, cruise at the rate limit, constant deceleration; a
// triangle when the distance is too short to reach the rate). The profile starts and ends at
// rest. The angle limits are pointing (tangent-plane) limits; the joint limiter downstream
// enforces the per-joint ones.
#pragma once

#include <cstdint>

#include "controller/control/reference_sample.hpp"

namespace zenith::ctl {

/// Pointing rate and acceleration limits, great-circle angle per second (squared).
struct TrajectoryLimits {
  double max_rate_rad_s = 0.0;
  double max_accel_rad_s2 = 0.0;
};

/// One-dimensional trapezoidal profile over a distance ≥ 0.
class TrapezoidalProfile {
 public:
  struct Sample {
    double position_rad = 0.0;
    double rate_rad_s = 0.0;
    double accel_rad_s2 = 0.0;
  };

  TrapezoidalProfile() = default;
  /// Preconditions: distance ≥ 0, limits > 0 (validated with the config).
  TrapezoidalProfile(double distance_rad, const TrajectoryLimits& limits) noexcept;

  Sample at(double t_s) const noexcept;
  double duration_s() const noexcept { return 2.0 * accel_time_s_ + cruise_time_s_; }
  double peak_rate_rad_s() const noexcept { return peak_rate_rad_s_; }

 private:
  double distance_rad_ = 0.0;
  double accel_rad_s2_ = 0.0;
  double accel_time_s_ = 0.0;
  double cruise_time_s_ = 0.0;
  double peak_rate_rad_s_ = 0.0;
};

/// Slew along the great circle from `from` to `to`, starting at bus time `start_ns`.
class GreatCircleSlew {
 public:
  GreatCircleSlew() = default;
  /// Unit vectors. For antipodal ends (never inside the workspace) an arbitrary great circle.
  GreatCircleSlew(const Vec3& from, const Vec3& to, const TrajectoryLimits& limits,
                  std::int64_t start_ns) noexcept;

  ReferenceSample evaluate(std::int64_t t_ns) const noexcept;

  std::int64_t start_ns() const noexcept { return start_ns_; }
  std::int64_t end_ns() const noexcept { return end_ns_; }
  double angle_rad() const noexcept { return angle_rad_; }
  const Vec3& target() const noexcept { return to_; }

 private:
  Vec3 from_ = Vec3::UnitZ();
  Vec3 to_ = Vec3::UnitZ();
  Vec3 axis_ = Vec3::UnitX();  ///< unit rotation axis from → to
  double angle_rad_ = 0.0;
  TrapezoidalProfile profile_;
  std::int64_t start_ns_ = 0;
  std::int64_t end_ns_ = 0;
};

/// Duration of a slew over an angle, ns (rounded up).
std::int64_t slew_duration_ns(double angle_rad, const TrajectoryLimits& limits) noexcept;

}  // namespace zenith::ctl
