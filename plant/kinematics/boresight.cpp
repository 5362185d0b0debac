// True boresight direction and its azimuth / elevation (conventions in the header).
#include "plant/kinematics/boresight.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace zenith::plant {

Eigen::Vector3d boresight_base(const MechanismGeometry& geometry,
                               const PlatformPose& pose) noexcept {
  return (pose.rotation * geometry.boresight_upper()).normalized();
}

Pointing pointing_of(const Eigen::Vector3d& direction_base) noexcept {
  constexpr double kDegPerRad = 180.0 / std::numbers::pi;
  Pointing p;
  const double norm = direction_base.norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    p.direction_base.setConstant(nan);
    p.azimuth_deg = p.elevation_deg = p.zenith_angle_deg = nan;
    return p;
  }
  p.direction_base = direction_base / norm;
  const Eigen::Vector3d& b = p.direction_base;
  const double horizontal = std::hypot(b.x(), b.y());
  p.zenith_angle_deg = std::atan2(horizontal, b.z()) * kDegPerRad;
  p.elevation_deg = 90.0 - p.zenith_angle_deg;
  if (horizontal <= kZenithHorizontalEpsilon) {
    p.azimuth_deg = 0.0;
  } else {
    double az = std::atan2(b.y(), b.x()) * kDegPerRad;
    if (az < 0.0) az += 360.0;
    if (az >= 360.0) az -= 360.0;  // -tiny + 360 rounds to 360
    p.azimuth_deg = az;
  }
  return p;
}

Pointing true_boresight(const MechanismGeometry& geometry, const PlatformPose& pose) noexcept {
  return pointing_of(boresight_base(geometry, pose));
}

}  // namespace zenith::plant
