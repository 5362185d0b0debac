// Two-mass drive train with backlash, compliance, transmission error, friction, brake and end
// stops (see the header).
#include "plant/physics/gear_train.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace zenith::plant {
namespace {

void require(bool ok, const char* field, const char* what) {
  if (!ok) throw std::invalid_argument(fmt::format("DriveParams.{}: {}", field, what));
}

}  // namespace

GearTrain::GearTrain(const DriveParams& params, double load_inertia_kg_m2, double joint_rad)
    : p_(params),
      n_(params.gear_ratio),
      motor_inertia_(params.motor_inertia_kg_m2 * params.gear_ratio * params.gear_ratio),
      load_inertia_(load_inertia_kg_m2),
      half_backlash_rad_(0.5 * params.backlash_arcmin * kRadPerArcmin),
      motor_viscous_(params.motor_viscous_Nm_s_rad * params.gear_ratio * params.gear_ratio),
      motor_coulomb_(params.motor_coulomb_Nm * params.gear_ratio),
      brake_torque_(params.brake_torque_Nm * params.gear_ratio),
      rigid_(params.stiffness_Nm_rad == 0.0) {
  validate(params);
  require(std::isfinite(load_inertia_kg_m2) && load_inertia_kg_m2 > 0.0, "joint_inertia_kg_m2",
          "load inertia must be > 0");
  for (std::size_t k = 0; k < 2; ++k) {
    te_amplitude_rad_[k] = params.transmission_error_arcsec[k] * kRadPerArcsec;
  }
  set_substep(125e-6);
  settle(joint_rad, 0.0);
}

void GearTrain::set_substep(double h_s) noexcept {
  h_ = h_s;
  const auto body = [h_s](double inertia, double viscous) {
    return Body{h_s / inertia, 1.0 / (1.0 + h_s * viscous / inertia)};
  };
  motor_body_ = body(motor_inertia_, motor_viscous_);
  load_body_ = body(load_inertia_, p_.joint_viscous_Nm_s_rad);
  rigid_body_ = body(motor_inertia_ + load_inertia_, motor_viscous_ + p_.joint_viscous_Nm_s_rad);
}

double GearTrain::highest_mode_rad_s() const noexcept {
  const double stop = std::sqrt(p_.stop_stiffness_Nm_rad /
                                (rigid_ ? motor_inertia_ + load_inertia_ : load_inertia_));
  if (rigid_) return stop;
  const double gear = std::sqrt(p_.stiffness_Nm_rad * (1.0 / motor_inertia_ + 1.0 / load_inertia_));
  return std::max(gear, stop);
}

double GearTrain::transmission_error_rad(double theta) const noexcept {
  return te_amplitude_rad_[0] * std::sin(theta + p_.transmission_error_phase_rad[0]) +
         te_amplitude_rad_[1] * std::sin(2.0 * theta + p_.transmission_error_phase_rad[1]);
}

void GearTrain::settle(double joint_rad, double external_torque_Nm) noexcept {
  q_ = joint_rad;
  v_ = omega_ = 0.0;
  theta_ = joint_rad;
  if (!rigid_) {
    // Equilibrium of the joint: tau_s = -tau_ext, so delta = sign(tau_s) (b/2 + |tau_s| / k).
    const double tau_s = -external_torque_Nm;
    const double delta =
        tau_s == 0.0
            ? 0.0
            : std::copysign(half_backlash_rad_ + std::abs(tau_s) / p_.stiffness_Nm_rad, tau_s);
    // theta + TE(theta) = q + delta: two fixed-point passes (|TE'| << 1).
    for (int k = 0; k < 3; ++k) theta_ = q_ + delta - transmission_error_rad(theta_);
    shaft_torque_ = tau_s;
  } else {
    for (int k = 0; k < 3; ++k) theta_ = q_ - transmission_error_rad(theta_);
    shaft_torque_ = 0.0;
  }
  begin_step();
}

void GearTrain::begin_step() noexcept {
  theta0_ = theta_;
  if (te_amplitude_rad_[0] == 0.0 && te_amplitude_rad_[1] == 0.0) {
    te0_ = te_slope_ = 0.0;
    return;
  }
  te0_ = transmission_error_rad(theta_);
  te_slope_ =
      te_amplitude_rad_[0] * std::cos(theta_ + p_.transmission_error_phase_rad[0]) +
      2.0 * te_amplitude_rad_[1] * std::cos(2.0 * theta_ + p_.transmission_error_phase_rad[1]);
}

double GearTrain::twist_torque_Nm(double delta, double delta_rate) const noexcept {
  if (delta > half_backlash_rad_) {
    return std::max(
        0.0, p_.stiffness_Nm_rad * (delta - half_backlash_rad_) + p_.damping_Nm_s_rad * delta_rate);
  }
  if (delta < -half_backlash_rad_) {
    return std::min(
        0.0, p_.stiffness_Nm_rad * (delta + half_backlash_rad_) + p_.damping_Nm_s_rad * delta_rate);
  }
  return 0.0;
}

double GearTrain::stop_torque_Nm(double q, double v) noexcept {
  if (q < p_.min_joint_rad) {
    hard_stop_ = -1;
    return std::max(
        0.0, p_.stop_stiffness_Nm_rad * (p_.min_joint_rad - q) - p_.stop_damping_Nm_s_rad * v);
  }
  if (q > p_.max_joint_rad) {
    hard_stop_ = 1;
    return std::min(
        0.0, p_.stop_stiffness_Nm_rad * (p_.max_joint_rad - q) - p_.stop_damping_Nm_s_rad * v);
  }
  hard_stop_ = 0;
  return 0.0;
}

void GearTrain::substep(const GearTrainInputs& in) noexcept {
  const double h = h_;
  const double te = te0_ + te_slope_ * (theta_ - theta0_);
  const double gain = 1.0 + te_slope_;  // d(gear output)/d(theta)
  const double drive = n_ * in.motor_torque_Nm;
  const double motor_coulomb = motor_coulomb_ + (in.brake ? brake_torque_ : 0.0);

  if (rigid_) {
    // One body: the motor and the joint move together (q = theta + TE).
    const double q = theta_ + te;
    const double v = omega_ * gain;
    const double stop = stop_torque_Nm(q, v);
    const double force = drive + (in.external_torque_Nm + stop) * gain;
    omega_ = in.jammed ? 0.0
                       : friction_step(omega_, force, motor_coulomb + p_.joint_coulomb_Nm,
                                       rigid_body_.h_over_inertia, rigid_body_.viscous_factor);
    theta_ += omega_ * h;
    q_ = theta_ + te0_ + te_slope_ * (theta_ - theta0_);
    v_ = omega_ * gain;
    shaft_torque_ = -(in.external_torque_Nm + stop);
    return;
  }

  const double delta = theta_ + te - q_;
  const double delta_rate = omega_ * gain - v_;
  shaft_torque_ = twist_torque_Nm(delta, delta_rate);
  const double stop = stop_torque_Nm(q_, v_);
  omega_ = friction_step(omega_, drive - gain * shaft_torque_, motor_coulomb,
                         motor_body_.h_over_inertia, motor_body_.viscous_factor);
  v_ = in.jammed
           ? 0.0
           : friction_step(v_, shaft_torque_ + in.external_torque_Nm + stop, p_.joint_coulomb_Nm,
                           load_body_.h_over_inertia, load_body_.viscous_factor);
  theta_ += omega_ * h;
  q_ += v_ * h;
}

}  // namespace zenith::plant
