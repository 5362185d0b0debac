// Mechanics of one leg's drive train: motor rotor, gearhead, joint, in joint units (motor angle
// theta = motor shaft angle / gear ratio, joint angle q = alpha).
//
//   gear output   = theta + TE(theta),  TE = A1 sin(theta + p1) + A2 sin(2 theta + p2)
//   twist         delta = theta + TE - q, dead band +-b/2 (backlash b)
//   shaft torque  tau_s = k (delta - b/2) + c delta'  for delta > b/2 (>= 0: teeth push, never
//                 pull), the mirror image below -b/2, 0 inside the dead band
//   motor         J_m N^2 theta'' = N tau_motor - tau_s - friction_m (- brake)
//   joint         J_q q''         = tau_s + tau_ext + tau_stop - friction_q
//   end stops     tau_stop = k_s (q_min - q) - c_s q' below q_min (>= 0), mirror above q_max
//
// Friction on both sides is viscous + Coulomb, the Coulomb part (and the brake, and a jammed
// joint) with static friction: a side sticks when the friction can stop it within the substep
// (implicit treatment, no chatter). Integration: semi-implicit Euler (velocities, then
// positions), with TE linearised about the motor angle at the start of each physics step (it
// moves by well under a milliradian per step). stiffness 0 makes the gear rigid: one body of
// inertia J_m N^2 + J_q with q = theta + TE.
#pragma once

#include "plant/physics/drive_params.hpp"

namespace zenith::plant {

struct GearTrainInputs {
  double motor_torque_Nm = 0.0;     ///< motor side
  double external_torque_Nm = 0.0;  ///< on the joint, + along alpha
  bool brake = false;
  bool jammed = false;
};

class GearTrain {
 public:
  /// load_inertia_kg_m2: everything on the joint side (joint_inertia + reflected payload).
  /// Throws std::invalid_argument for non-physical parameters.
  GearTrain(const DriveParams& params, double load_inertia_kg_m2, double joint_rad);

  /// Places the train at rest at `joint_rad`, with the gear twisted (or its teeth against the
  /// side) as external_torque_Nm needs, so that a run starts in equilibrium.
  void settle(double joint_rad, double external_torque_Nm) noexcept;

  /// Sets the substep length (precomputes the per-substep factors). Default: 125 us.
  void set_substep(double h_s) noexcept;
  /// Linearises the transmission error about the current motor angle (call once per step).
  void begin_step() noexcept;
  void substep(const GearTrainInputs& in) noexcept;

  double motor_rad() const noexcept { return theta_; }  ///< joint units
  double motor_rad_s() const noexcept { return omega_; }
  double joint_rad() const noexcept { return q_; }
  double joint_rad_s() const noexcept { return v_; }
  double shaft_torque_Nm() const noexcept { return shaft_torque_; }
  int hard_stop() const noexcept { return hard_stop_; }

  double motor_inertia_joint_kg_m2() const noexcept { return motor_inertia_; }  ///< J_m N^2
  double load_inertia_kg_m2() const noexcept { return load_inertia_; }
  bool rigid() const noexcept { return rigid_; }
  /// Largest natural frequency of the train (gear or end-stop spring), rad/s.
  double highest_mode_rad_s() const noexcept;

 private:
  double transmission_error_rad(double theta) const noexcept;
  double twist_torque_Nm(double delta, double delta_rate) const noexcept;
  double stop_torque_Nm(double q, double v) noexcept;

  DriveParams p_;
  double n_;
  double motor_inertia_;  // J_m N^2
  double load_inertia_;
  double half_backlash_rad_;
  double motor_viscous_;  // N^2 c_m
  double motor_coulomb_;  // N tau_c
  double brake_torque_;   // N tau_brake
  std::array<double, 2> te_amplitude_rad_{};
  bool rigid_;

  // Per-substep factors (set_substep): h, h / J, 1 / (1 + h c / J) for each body.
  struct Body {
    double h_over_inertia = 0.0;
    double viscous_factor = 1.0;
  };
  double h_ = 0.0;
  Body motor_body_, load_body_, rigid_body_;

  double theta_ = 0.0, omega_ = 0.0, q_ = 0.0, v_ = 0.0;
  double te0_ = 0.0, te_slope_ = 0.0, theta0_ = 0.0;
  double shaft_torque_ = 0.0;
  int hard_stop_ = 0;
};

/// One implicit friction step: the velocity after h under force f with Coulomb level `coulomb`
/// (static friction: 0 if it can stop the body within the step) and viscous coefficient c, given
/// h / J and 1 / (1 + h c / J).
inline double friction_step(double v, double f, double coulomb, double h_over_inertia,
                            double viscous_factor) noexcept {
  const double v_free = v + h_over_inertia * f;
  const double stop = h_over_inertia * coulomb;
  if (v_free > stop) return (v_free - stop) * viscous_factor;
  if (v_free < -stop) return (v_free + stop) * viscous_factor;
  return 0.0;
}

}  // namespace zenith::plant
