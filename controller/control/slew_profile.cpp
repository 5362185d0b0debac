#include "controller/control/slew_profile.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace zenith::ctl {

TrapezoidalProfile::TrapezoidalProfile(double distance_rad, const TrajectoryLimits& l) noexcept
    : distance_rad_(std::max(0.0, distance_rad)), accel_rad_s2_(l.max_accel_rad_s2) {
  const double v = l.max_rate_rad_s, a = l.max_accel_rad_s2;
  if (distance_rad_ >= v * v / a) {
    accel_time_s_ = v / a;
    cruise_time_s_ = (distance_rad_ - v * v / a) / v;
    peak_rate_rad_s_ = v;
  } else {
    accel_time_s_ = std::sqrt(distance_rad_ / a);
    peak_rate_rad_s_ = a * accel_time_s_;
  }
}

TrapezoidalProfile::Sample TrapezoidalProfile::at(double t) const noexcept {
  const double a = accel_rad_s2_, ta = accel_time_s_, tc = cruise_time_s_;
  const double vp = peak_rate_rad_s_;
  if (t <= 0.0) return {};
  if (t < ta) return {0.5 * a * t * t, a * t, a};
  const double s_accel = 0.5 * a * ta * ta;
  if (t < ta + tc) return {s_accel + vp * (t - ta), vp, 0.0};
  const double td = t - ta - tc;  // into the deceleration
  if (td < ta) return {s_accel + vp * tc + vp * td - 0.5 * a * td * td, vp - a * td, -a};
  return {distance_rad_, 0.0, 0.0};
}

std::int64_t slew_duration_ns(double angle_rad, const TrajectoryLimits& limits) noexcept {
  return static_cast<std::int64_t>(
      std::ceil(TrapezoidalProfile(angle_rad, limits).duration_s() * 1e9));
}

GreatCircleSlew::GreatCircleSlew(const Vec3& from, const Vec3& to, const TrajectoryLimits& limits,
                                 std::int64_t start_ns) noexcept
    : from_(from), to_(to), start_ns_(start_ns) {
  angle_rad_ = great_circle_rad(from, to);
  const Vec3 cross = from.cross(to);
  if (cross.norm() > 1e-12) {
    axis_ = cross.normalized();
  } else {
    // Same or antipodal: any axis perpendicular to `from` (unused when the angle is zero).
    axis_ = from.unitOrthogonal();
  }
  profile_ = TrapezoidalProfile(angle_rad_, limits);
  end_ns_ = start_ns_ + slew_duration_ns(angle_rad_, limits);
}

ReferenceSample GreatCircleSlew::evaluate(std::int64_t t_ns) const noexcept {
  ReferenceSample out;
  if (t_ns >= end_ns_) {
    out.boresight = to_;
    return out;
  }
  const auto s = profile_.at(static_cast<double>(t_ns - start_ns_) * 1e-9);
  // Rotation by s about the axis: b = cos s · from + sin s · (axis × from); the axis is
  // perpendicular to `from`, so no axial term.
  const Vec3 side = axis_.cross(from_);
  out.boresight = (std::cos(s.position_rad) * from_ + std::sin(s.position_rad) * side).normalized();
  const Vec3 direction = axis_.cross(out.boresight);  // unit, tangent at b
  const auto t = tangent_basis(out.boresight);
  out.velocity_rad_s = t.transpose() * (s.rate_rad_s * direction);
  // The centripetal part −rate² b is normal to the sphere; the tangential part is accel·direction.
  out.accel_rad_s2 = t.transpose() * (s.accel_rad_s2 * direction);
  return out;
}

}  // namespace zenith::ctl
