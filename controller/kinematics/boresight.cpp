#include "controller/kinematics/boresight.hpp"

#include <cmath>

namespace zenith::ctl {

double wrap_two_pi(double angle_rad) noexcept {
  double wrapped = std::fmod(angle_rad, kTwoPi);
  if (wrapped < 0.0) wrapped += kTwoPi;
  // fmod of a tiny negative number plus 2π can round to exactly 2π.
  return wrapped >= kTwoPi ? 0.0 : wrapped;
}

Vec3 boresight_from_pointing(const Pointing& pointing) noexcept {
  const double ce = std::cos(pointing.el_rad);
  return {ce * std::cos(pointing.az_rad), ce * std::sin(pointing.az_rad),
          std::sin(pointing.el_rad)};
}

Pointing pointing_from_boresight(const Vec3& b) noexcept {
  const double horizontal = std::hypot(b.x(), b.y());
  Pointing p;
  p.el_rad = std::atan2(b.z(), horizontal);
  p.az_rad = horizontal == 0.0 ? 0.0 : wrap_two_pi(std::atan2(b.y(), b.x()));
  return p;
}

Vec3 mid_plane_normal_from_boresight(const Vec3& b) noexcept {
  return (b + Vec3::UnitZ()).normalized();
}

Vec3 boresight_from_mid_plane_normal(const Vec3& n) noexcept {
  return 2.0 * n.z() * n - Vec3::UnitZ();
}

Eigen::Matrix<double, 3, 2> tangent_basis(const Vec3& b) noexcept {
  const double k = 1.0 / (1.0 + b.z());
  Eigen::Matrix<double, 3, 2> basis;
  basis << 1.0 - b.x() * b.x() * k, -b.x() * b.y() * k,  //
      -b.x() * b.y() * k, 1.0 - b.y() * b.y() * k,       //
      -b.x(), -b.y();
  return basis;
}

double great_circle_rad(const Vec3& a, const Vec3& b) noexcept {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

Vec2 pointing_error_rad(const Vec3& commanded, const Vec3& actual) noexcept {
  const double c = commanded.dot(actual);
  const Vec3 tangential = actual - c * commanded;
  const double s = tangential.norm();
  // θ/sin θ → 1 as θ → 0; below 1e-300 the direction is meaningless and the error is zero.
  const double scale = s > 1e-300 ? std::atan2(s, c) / s : 1.0;
  return tangent_basis(commanded).transpose() * (scale * tangential);
}

Vec3 offset_boresight(const Vec3& b, const Vec2& offset_rad) noexcept {
  const Vec3 t = tangent_basis(b) * offset_rad;
  const double theta = t.norm();
  if (theta < 1e-300) return b;
  return (std::cos(theta) * b + (std::sin(theta) / theta) * t).normalized();
}

Vec2 tangent_velocity_rad_s(const Pointing& p, double az_rate_rad_s,
                            double el_rate_rad_s) noexcept {
  const double ce = std::cos(p.el_rad), se = std::sin(p.el_rad);
  const double ca = std::cos(p.az_rad), sa = std::sin(p.az_rad);
  const Vec3 d_az(-ce * sa, ce * ca, 0.0);
  const Vec3 d_el(-se * ca, -se * sa, ce);
  const Vec3 velocity = d_az * az_rate_rad_s + d_el * el_rate_rad_s;
  return tangent_basis(boresight_from_pointing(p)).transpose() * velocity;
}

}  // namespace zenith::ctl
