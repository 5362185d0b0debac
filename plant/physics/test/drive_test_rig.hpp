// A single drive on a fixed load, with a SYNC-driven target schedule, for the drive tests.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>

#include "plant/physics/servo_drive.hpp"

namespace zenith::plant::test {

inline constexpr std::int64_t kMs = 1'000'000;
inline constexpr double kPi = std::numbers::pi;
/// The typical plant's joint-side load: lower link (0.02) + the payload's reflected inertia (3.97).
inline constexpr double kLoadInertia_kg_m2 = 3.99;
inline constexpr double kHome_rad = 0.5824;

/// Quiet drive: no friction, backlash or transmission error (each test adds what it studies).
inline DriveParams clean_drive() {
  DriveParams p;
  p.motor_coulomb_Nm = p.motor_viscous_Nm_s_rad = 0.0;
  p.joint_coulomb_Nm = p.joint_viscous_Nm_s_rad = 0.0;
  p.backlash_arcmin = 0.0;
  p.transmission_error_arcsec = {0.0, 0.0};
  return p;
}

inline DriveParams rigid(DriveParams p) {
  p.stiffness_Nm_rad = 0.0;
  p.backlash_arcmin = 0.0;
  return p;
}

class DriveRig {
 public:
  explicit DriveRig(const DriveParams& params, double external_torque_Nm = 0.0,
                    const MotorEncoderParams& encoder = {}, int substeps = 4)
      : drive(params, encoder, kLoadInertia_kg_m2, kHome_rad, kMs, substeps),
        sync_period_ns(params.nominal_sync_period_ns) {
    drive.settle(kHome_rad, external_torque_Nm);
    drive.set_external_torque(external_torque_Nm);
  }

  void enable() { send(drive.feedback().position_joint_rad); }
  /// A new target at the current time (the SYNC it is latched at), with the power stage state.
  void send(double target_rad, bool enabled = true, bool quick_stop = false) {
    target = target_rad;
    drive.set_demand({enabled, quick_stop, target_rad, drive.time_ns(), ++count});
  }
  /// Runs for duration_ns, calling on_sync (which may send a target) every SYNC period and
  /// on_step after every 1 ms step.
  void run(std::int64_t duration_ns, const std::function<void()>& on_sync,
           const std::function<void()>& on_step = {}) {
    const std::int64_t end = drive.time_ns() + duration_ns;
    while (drive.time_ns() < end) {
      if (on_sync && drive.time_ns() % sync_period_ns == 0) on_sync();
      drive.step();
      if (on_step) on_step();
    }
  }
  void hold(std::int64_t duration_ns) { run(duration_ns, {}); }

  double joint() const { return drive.truth().joint_rad; }
  double motor() const { return drive.truth().motor_joint_rad; }
  double time_s() const { return static_cast<double>(drive.time_ns()) * 1e-9; }

  ServoDrive drive;
  std::int64_t sync_period_ns;
  double target = kHome_rad;
  std::uint32_t count = 0;
};

/// Amplitude ratio of the reported (motor-encoder) position to a small sine target at f_hz
/// (lock-in over whole periods after a settling time), targets every 1 ms.
inline double position_gain(DriveParams p, double f_hz, double amplitude_rad = 1e-4) {
  p.nominal_sync_period_ns = kMs;
  DriveRig rig(p);
  rig.sync_period_ns = kMs;
  rig.enable();
  const double settle_s = 0.3;
  const double periods = std::ceil(20.0 * f_hz * 0.1) + 10.0;
  const double end_s = settle_s + periods / f_hz;
  double c = 0.0, s = 0.0;
  int n = 0;
  rig.run(
      static_cast<std::int64_t>(std::ceil(end_s * 1e3)) * kMs,
      [&] { rig.send(kHome_rad + amplitude_rad * std::sin(2.0 * kPi * f_hz * rig.time_s())); },
      [&] {
        const double t = rig.time_s();
        if (t <= settle_s || t > end_s) return;
        const double y = rig.drive.feedback().position_joint_rad - kHome_rad;
        c += y * std::cos(2.0 * kPi * f_hz * t);
        s += y * std::sin(2.0 * kPi * f_hz * t);
        ++n;
      });
  return 2.0 * std::hypot(c, s) / n / amplitude_rad;
}

}  // namespace zenith::plant::test
