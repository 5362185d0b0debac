// Payload weight, potential energy and spatial inertia (see the header).
#include "plant/physics/payload.hpp"

#include <stdexcept>

namespace zenith::plant {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) noexcept {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

}  // namespace

Wrench point_force_wrench(const PlatformPose& pose, const Eigen::Vector3d& point_upper_m,
                          const Eigen::Vector3d& force_N) noexcept {
  return {force_N, (pose.rotation * point_upper_m).cross(force_N)};
}

Wrench gravity_wrench(const PayloadParams& payload, const PlatformPose& pose) noexcept {
  return point_force_wrench(pose, payload.com_upper_m,
                            {0.0, 0.0, -payload.mass_kg * payload.gravity_m_s2});
}

double potential_energy_J(const PayloadParams& payload, const PlatformPose& pose) noexcept {
  const Eigen::Vector3d com = pose.position_m + pose.rotation * payload.com_upper_m;
  return payload.mass_kg * payload.gravity_m_s2 * com.z();
}

Matrix6d spatial_inertia_about_c(const PayloadParams& payload, const PlatformPose& pose) noexcept {
  const double m = payload.mass_kg;
  const Eigen::Matrix3d s = skew(pose.rotation * payload.com_upper_m);
  const Eigen::Matrix3d inertia_com =
      pose.rotation * payload.inertia_com_kg_m2.asDiagonal() * pose.rotation.transpose();
  Matrix6d out;
  out.topLeftCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
  out.topRightCorner<3, 3>() = -m * s;
  out.bottomLeftCorner<3, 3>() = m * s;
  out.bottomRightCorner<3, 3>() = inertia_com - m * s * s;
  return out;
}

void validate(const PayloadParams& payload) {
  if (!(std::isfinite(payload.mass_kg) && payload.mass_kg >= 0.0)) {
    throw std::invalid_argument("PayloadParams.mass_kg: must be >= 0");
  }
  if (!payload.com_upper_m.allFinite()) {
    throw std::invalid_argument("PayloadParams.com_upper_m: must be finite");
  }
  if (!(payload.inertia_com_kg_m2.allFinite() && payload.inertia_com_kg_m2.minCoeff() >= 0.0)) {
    throw std::invalid_argument("PayloadParams.inertia_com_kg_m2: must be >= 0");
  }
  if (!(std::isfinite(payload.gravity_m_s2) && payload.gravity_m_s2 >= 0.0)) {
    throw std::invalid_argument("PayloadParams.gravity_m_s2: must be >= 0");
  }
}

}  // namespace zenith::plant
