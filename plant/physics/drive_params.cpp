// Range checks of the drive parameters (those that do not depend on the load or the step).
#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "plant/physics/drive_params.hpp"

namespace zenith::plant {
namespace {

void require(bool ok, const char* field, const char* what) {
  if (!ok) throw std::invalid_argument(fmt::format("DriveParams.{}: {}", field, what));
}

bool nonneg(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

void validate(const DriveParams& params) {
  require(std::isfinite(params.gear_ratio) && params.gear_ratio >= 1.0, "gear_ratio",
          "must be >= 1");
  require(std::isfinite(params.motor_inertia_kg_m2) && params.motor_inertia_kg_m2 > 0.0,
          "motor_inertia_kg_m2", "must be > 0");
  require(std::isfinite(params.joint_inertia_kg_m2) && params.joint_inertia_kg_m2 >= 0.0,
          "joint_inertia_kg_m2", "must be >= 0");
  require(nonneg(params.motor_viscous_Nm_s_rad), "motor_viscous_Nm_s_rad", "must be >= 0");
  require(nonneg(params.motor_coulomb_Nm), "motor_coulomb_Nm", "must be >= 0");
  require(nonneg(params.joint_viscous_Nm_s_rad), "joint_viscous_Nm_s_rad", "must be >= 0");
  require(nonneg(params.joint_coulomb_Nm), "joint_coulomb_Nm", "must be >= 0");
  require(nonneg(params.backlash_arcmin), "backlash_arcmin", "must be >= 0");
  require(nonneg(params.stiffness_Nm_rad), "stiffness_Nm_rad", "must be >= 0 (0 = rigid)");
  require(nonneg(params.damping_Nm_s_rad), "damping_Nm_s_rad", "must be >= 0");
  require(params.stiffness_Nm_rad != 0.0 || params.backlash_arcmin == 0.0, "backlash_arcmin",
          "must be 0 with a rigid gear (stiffness_Nm_rad 0)");
  for (std::size_t k = 0; k < 2; ++k) {
    require(nonneg(params.transmission_error_arcsec[k]), "transmission_error_arcsec",
            "must be >= 0");
    require(std::isfinite(params.transmission_error_phase_rad[k]), "transmission_error_phase_rad",
            "must be finite");
  }
  require(std::isfinite(params.min_joint_rad) && std::isfinite(params.max_joint_rad) &&
              params.min_joint_rad < params.max_joint_rad,
          "min_joint_rad", "must be finite and below max_joint_rad");
  require(std::isfinite(params.stop_stiffness_Nm_rad) && params.stop_stiffness_Nm_rad > 0.0,
          "stop_stiffness_Nm_rad", "must be > 0");
  require(nonneg(params.stop_damping_Nm_s_rad), "stop_damping_Nm_s_rad", "must be >= 0");
  require(nonneg(params.brake_torque_Nm), "brake_torque_Nm", "must be >= 0");
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  require(positive(params.max_motor_speed_rad_s), "max_motor_speed_rad_s", "must be > 0");
  require(positive(params.max_acceleration_rad_s2), "max_acceleration_rad_s2", "must be > 0");
  require(positive(params.max_motor_torque_Nm), "max_motor_torque_Nm", "must be > 0");
  require(positive(params.quick_stop_decel_rad_s2), "quick_stop_decel_rad_s2", "must be > 0");
  require(positive(params.position_bandwidth_hz), "position_bandwidth_hz", "must be > 0");
  require(positive(params.velocity_bandwidth_hz) &&
              params.velocity_bandwidth_hz >= 2.0 * params.position_bandwidth_hz,
          "velocity_bandwidth_hz", "must be at least twice position_bandwidth_hz");
  require(std::isfinite(params.velocity_integral_ratio) && params.velocity_integral_ratio >= 0.0 &&
              params.velocity_integral_ratio <= 1.0,
          "velocity_integral_ratio", "must be in [0, 1]");
  require(positive(params.velocity_filter_hz), "velocity_filter_hz", "must be > 0");
  require(std::isfinite(params.velocity_feedforward) && params.velocity_feedforward >= 0.0 &&
              params.velocity_feedforward <= 1.5,
          "velocity_feedforward", "must be in [0, 1.5]");
  require(std::isfinite(params.torque_feedforward) && params.torque_feedforward >= 0.0 &&
              params.torque_feedforward <= 1.5,
          "torque_feedforward", "must be in [0, 1.5]");
  require(std::isfinite(params.standstill_velocity_rad_s) && params.standstill_velocity_rad_s > 0.0,
          "standstill_velocity_rad_s", "must be > 0");
  require(params.standstill_window_ns >= 0, "standstill_window_ns", "must be >= 0");
}

}  // namespace zenith::plant
