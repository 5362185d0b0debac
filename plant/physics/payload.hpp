// The moving payload on the upper platform (platform + reflector + feed) as a rigid body, and the
// loads it puts on the mechanism: its weight and its inertia, as wrenches / a spatial inertia
// about the upper frame origin C in the base frame, ready for the virtual-work map of
// mechanism_statics.hpp.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "plant/kinematics/forward_solver.hpp"
#include "plant/physics/thermal_model.hpp"
#include "plant/physics/wind_model.hpp"

namespace zenith::plant {

struct PayloadParams {
  double mass_kg = 6.0;                                 ///< platform + reflector + feed
  Eigen::Vector3d com_upper_m{0.0, 0.0, 0.10};          ///< centre of mass, upper frame
  Eigen::Vector3d inertia_com_kg_m2{0.35, 0.35, 0.50};  ///< principal, about the CoM, along X Y Z
  double gravity_m_s2 = 9.80665;
};

/// Everything that loads or strains the mount besides the drives themselves.
struct LoadParams {
  PayloadParams payload;
  WindParams wind;
  ThermalParams thermal;  ///< the temperatures the mount sees, and its expansion
};

/// A force and its moment about C, base frame.
struct Wrench {
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment_Nm = Eigen::Vector3d::Zero();
};

/// A force applied at a point of the platform (upper frame), as a wrench about C.
Wrench point_force_wrench(const PlatformPose& pose, const Eigen::Vector3d& point_upper_m,
                          const Eigen::Vector3d& force_N) noexcept;

/// The payload's weight, -m g z at its centre of mass.
Wrench gravity_wrench(const PayloadParams& payload, const PlatformPose& pose) noexcept;

/// m g z_com: the potential energy whose -gradient in alpha the gravity torques are.
double potential_energy_J(const PayloadParams& payload, const PlatformPose& pose) noexcept;

/// 6 x 6 spatial inertia about C in the twist coordinates [dp; dphi] (base frame):
/// [[m I, -m [s]x], [m [s]x, I_c - m [s]x^2]], s = R com.
Matrix6d spatial_inertia_about_c(const PayloadParams& payload, const PlatformPose& pose) noexcept;

/// Throws std::invalid_argument unless mass >= 0, inertias >= 0, gravity >= 0, all finite.
void validate(const PayloadParams& payload);

}  // namespace zenith::plant
