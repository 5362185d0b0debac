// Parameters and plain-data interface of one lower-joint drive: servo motor + gearhead + joint,
// and the drive's own cascaded loops in cyclic synchronous position (CSP) mode.
//
// Units: "joint side" quantities are at the gear output (alpha), "motor side" at the motor shaft;
// a motor angle divided by gear_ratio is expressed "in joint units". Defaults are the `typical`
// profile; docs/plant-model.md says where each figure comes from.
#pragma once

#include <array>
#include <cstdint>
#include <numbers>

namespace zenith::plant {

inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;
inline constexpr double kRadPerArcmin = kRadPerDeg / 60.0;
inline constexpr double kRadPerArcsec = kRadPerDeg / 3600.0;

struct DriveParams {
  // Motor and gear.
  double gear_ratio = 100.0;             ///< motor revolutions per joint revolution
  double motor_inertia_kg_m2 = 0.8e-4;   ///< rotor + brake + gear input, motor side
  double joint_inertia_kg_m2 = 0.02;     ///< lower link + gear output, joint side (the
                                         ///< platform's reflected inertia is added by the plant)
  double motor_viscous_Nm_s_rad = 5e-5;  ///< motor side
  double motor_coulomb_Nm = 0.05;        ///< motor side (gear no-load running torque)
  double joint_viscous_Nm_s_rad = 0.05;  ///< joint bearing
  double joint_coulomb_Nm = 0.2;         ///< joint bearing
  double backlash_arcmin = 3.0;          ///< total dead band at the gear output
  double stiffness_Nm_rad = 2.0e5;       ///< torsional, joint side; 0 = rigid (no backlash then)
  double damping_Nm_s_rad = 100.0;       ///< torsional, acts while the teeth are in contact
  /// Transmission error amplitudes, once and twice per output revolution, and their phases.
  std::array<double, 2> transmission_error_arcsec = {20.0, 10.0};
  std::array<double, 2> transmission_error_phase_rad = {0.0, 0.0};

  // Drive limits (CiA 402: 0x6080 max motor speed, 0x6072 max torque, 0x6085 quick stop dec.).
  double max_motor_speed_rad_s = 314.16;  ///< 3000 rpm
  double max_acceleration_rad_s2 = 10.0;  ///< joint side, on the velocity command
  double max_motor_torque_Nm = 3.8;       ///< peak, motor side
  double quick_stop_decel_rad_s2 = 2.0;   ///< joint side

  // Hard joint stops (end stops at alpha limits): stiff spring-damper on the joint.
  double min_joint_rad = 5.0 * kRadPerDeg;
  double max_joint_rad = 65.0 * kRadPerDeg;
  double stop_stiffness_Nm_rad = 5.0e5;
  double stop_damping_Nm_s_rad = 800.0;

  /// Holding brake on the motor shaft, engaged while the power stage is disabled, motor side.
  double brake_torque_Nm = 2.5;

  // The drive's loops, closed on the motor encoder. Gains follow from the bandwidths and the
  // inertia the drive was tuned for (motor + load, rigid), see servo_drive.hpp.
  double position_bandwidth_hz = 20.0;  ///< -3 dB of the rigid-body position loop
  double velocity_bandwidth_hz = 80.0;
  double velocity_integral_ratio = 0.25;  ///< PI corner / velocity crossover
  double velocity_filter_hz = 2000.0;     ///< first-order filter of the encoder velocity
  double velocity_feedforward = 1.0;      ///< gain on the interpolated target velocity
  double torque_feedforward = 1.0;        ///< acceleration feed-forward gain (J dv_cmd/dt)
  std::int64_t nominal_sync_period_ns = 10'000'000;  ///< interpolation period before two targets
  double standstill_velocity_rad_s = 0.002;          ///< joint side
  std::int64_t standstill_window_ns = 10'000'000;
};

/// Range checks that do not depend on the load or the step; throws std::invalid_argument naming
/// the field ("DriveParams.<field>: ...").
void validate(const DriveParams& params);

/// What the CANopen drive node hands to the physics (from controlword and RPDOs).
struct DriveDemand {
  bool enabled = false;             ///< power stage on, loops active (operation enabled)
  bool quick_stop = false;          ///< quick stop active: ramp down at quick_stop_decel, then hold
  double target_joint_rad = 0.0;    ///< CSP target (0x607A) in joint units
  std::int64_t target_sync_ns = 0;  ///< the SYNC at which the drive latches it
  std::uint32_t target_count = 0;   ///< changes with every new target (the RPDO counter)
};

/// What the drive reports (statusword bits and TPDO values), from its motor encoder.
struct DriveFeedback {
  double position_joint_rad = 0.0;    ///< 0x6064: motor encoder / gear ratio
  double velocity_joint_rad_s = 0.0;  ///< 0x606C: filtered encoder velocity / gear ratio
  double following_error_rad = 0.0;   ///< 0x60F4: position demand - position actual
  double torque_motor_Nm = 0.0;       ///< 0x6077 (motor side)
  std::int64_t motor_counts = 0;      ///< raw multi-turn motor encoder count
  bool standstill = false;            ///< |velocity| below threshold for the window (and, in a
                                      ///< quick stop, the ramp finished)
  bool at_limit = false;              ///< internal limit active: end stop, torque or speed limit
  bool at_hard_stop = false;          ///< the joint is on an end stop (limit switch)
};

/// Fault-timeline hooks; all off by default.
struct DriveFaults {
  bool stall = false;                      ///< the motor cannot produce more than stall_torque_Nm
  double stall_torque_Nm = 0.05;           ///< motor side
  bool jammed = false;                     ///< the joint side is locked where it is
  double added_following_error_rad = 0.0;  ///< the loop settles this far behind its demand
};

/// Ground truth of one drive (for the plant's truth output; the controller never sees it).
struct DriveTruth {
  double joint_rad = 0.0;  ///< true alpha
  double joint_velocity_rad_s = 0.0;
  double motor_joint_rad = 0.0;     ///< true motor angle / gear ratio
  double target_joint_rad = 0.0;    ///< last latched CSP target
  double demand_joint_rad = 0.0;    ///< interpolated position demand
  double motor_torque_Nm = 0.0;     ///< applied, motor side
  double shaft_torque_Nm = 0.0;     ///< through the gear, joint side
  double external_torque_Nm = 0.0;  ///< gravity + wind on the joint
  bool brake_engaged = true;
  bool torque_limited = false;
  bool speed_limited = false;
  int hard_stop = 0;  ///< -1 on the lower stop, +1 on the upper, 0 free
};

}  // namespace zenith::plant
