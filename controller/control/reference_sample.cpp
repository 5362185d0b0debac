#include "controller/control/reference_sample.hpp"

namespace zenith::ctl {

ReferenceSample normalised_reference(const Vec3& c, const Vec3& c_dot,
                                     const Vec3& c_ddot) noexcept {
  const double r = c.norm();
  ReferenceSample out;
  out.boresight = c / r;
  const Vec3& b = out.boresight;
  const Vec3 b_dot = (c_dot - b * b.dot(c_dot)) / r;
  const Vec3 b_ddot =
      (c_ddot - b * b.dot(c_ddot) - 2.0 * b.dot(c_dot) * b_dot - b_dot.dot(c_dot) * b) / r;
  const auto t = tangent_basis(b);
  out.velocity_rad_s = t.transpose() * b_dot;
  out.accel_rad_s2 = t.transpose() * b_ddot;
  return out;
}

}  // namespace zenith::ctl
