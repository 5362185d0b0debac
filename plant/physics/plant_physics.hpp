// The plant's physics: three lower-joint servo drives on the real (erroneous) mechanism, loaded by
// the payload's weight and the wind, stepped in virtual time (1 ms default).
//
// One step (step()):
//   1. wind speed for the step; external joint torques = gravity + wind through the statics of the
//      last forward solve (tau = S^T wrench, mechanism_statics.hpp), held over the step;
//   2. each drive advances `substeps` substeps (loops + drive-train mechanics);
//   3. kinematics from the true alpha: a full, warm-started ForwardSolver::solve when due (at
//      least every kinematics_every_steps steps, and whenever alpha moved more than
//      linearisation_limit_rad since the last solve), else the first-order update from the last
//      solve: beta = beta_s + (dbeta/dalpha)(alpha - alpha_s), pose = pose_s (+) S (alpha -
//      alpha_s). Its error is second order: with the default 1e-3 rad limit under 1e-7 rad in
//      beta (0.001 LSB of a 16-bit encoder; tests bound it against solving every step), and
//      truth() refines the pose with one Newton step. kinematics_every_steps = 1 solves every
//      step;
//   4. the beta history (for the encoders) gets (t, beta); end-stop contacts become events.
// The mount gives under its load (mount_deflection.hpp): at each full solve the forces through the
// middle joints give their offsets (joint clearance, link compliance), which the next solve walks
// to; the reflector's own compliance turns the published boresight. Its temperature
// (thermal_model.hpp) rescales the geometry every update_period_ns: the solver re-converges on the
// expanded geometry (ForwardSolver::set_geometry) and the kinematics carry on from there.
// A solve with a status other than ok is an EVENT (solver_failed with its status, then
// solver_recovered), never a jump: pose and beta hold the last good solution (pose_valid false)
// and the solve is retried every kinematics_every_steps steps.
//
// Loads: the payload's reflected inertia diag(S^T M6 S) at the initial pose is added to each
// joint as a constant (the off-diagonal coupling of the legs through the platform is left out:
// the drives' position loops hold the other legs). The drives start at rest, in equilibrium under
// the initial load, disabled (brake on).
//
// Everything after construction is noexcept and allocation-free. Not copyable or movable: the
// encoders keep a reference to the beta history.
#pragma once

#include <array>
#include <cstdint>

#include "plant/kinematics/boresight.hpp"
#include "plant/kinematics/forward_solver.hpp"
#include "plant/physics/mechanism_statics.hpp"
#include "plant/physics/payload.hpp"
#include "plant/physics/plant_events.hpp"
#include "plant/physics/plant_params.hpp"
#include "plant/physics/servo_drive.hpp"
#include "plant/physics/thermal_model.hpp"
#include "plant/physics/wind_model.hpp"
#include "plant/sensors/joint_history.hpp"

namespace zenith::plant {

/// Ground truth of the mechanism at time_ns (the controller never sees it).
struct MechanismTruth {
  std::int64_t time_ns = 0;
  JointAngles alpha_rad{};  ///< true lower joint angles
  JointAngles beta_rad{};   ///< true upper joint angles (what the history holds)
  PlatformPose pose;
  Pointing boresight;
  bool pose_valid = true;  ///< false while the solver fails: pose/beta are the last good ones
  SolveStatus solver_status = SolveStatus::ok;  ///< of the last full solve
  double solver_rcond = 0.0;                    ///< of the last full solve
  std::int64_t last_solve_ns = 0;
  std::array<double, 3> gravity_torque_Nm{};  ///< on each joint, + along alpha
  std::array<double, 3> wind_torque_Nm{};
  double wind_speed_m_s = 0.0;
  /// Force through each middle joint, lower link on upper link, at the last full solve (N, base).
  std::array<Eigen::Vector3d, 3> joint_force_N = zero_vectors();
  /// The middle joints' offsets the pose was solved with (lower-link frames, m).
  LinkEndOffsets link_end_offset_m = zero_vectors();
  /// The reflector's rotation on the platform under the load (base frame, rad), in boresight.
  Eigen::Vector3d reflector_rotation_rad = Eigen::Vector3d::Zero();
  std::array<double, 3> leg_temperature_c{};  ///< as the geometry has it now
};

class PlantPhysics {
 public:
  /// Throws std::invalid_argument for bad parameters, or when the initial pose does not solve.
  /// geometry: the mechanism as built, at the thermal reference temperature.
  PlantPhysics(const PlantParams& params, const MechanismGeometry& geometry,
               const ForwardSolverConfig& solver_config = {});
  PlantPhysics(const PlantPhysics&) = delete;
  PlantPhysics& operator=(const PlantPhysics&) = delete;

  std::int64_t time_ns() const noexcept { return time_ns_; }
  std::int64_t step_ns() const noexcept { return step_ns_; }

  /// leg 0..2 (out-of-range legs are ignored).
  void set_demand(int leg, const DriveDemand& demand) noexcept;
  void set_drive_faults(int leg, const DriveFaults& faults) noexcept;
  void set_wind_gust(const WindGust& gust) noexcept { wind_.set_gust(gust); }

  void step() noexcept;
  /// Steps while time_ns() < t_ns (ends at the first step boundary at or after t_ns).
  void advance_to(std::int64_t t_ns) noexcept;

  DriveFeedback feedback(int leg) const noexcept;
  DriveTruth drive_truth(int leg) const noexcept;
  /// The mechanism's truth now (evaluates the pose, refined by one Newton step, and the
  /// boresight; about 1 us).
  MechanismTruth truth() const noexcept;
  /// (t, beta) after every step, for the upper encoders.
  const JointHistory& beta_history() const noexcept { return history_; }

  /// Oldest event first; false when there is none.
  bool pop_event(PlantEvent& event) noexcept { return events_.pop(event); }
  const EventQueue& events() const noexcept { return events_; }

  /// The geometry now: as built, expanded to the current temperatures, with the middle joints'
  /// offsets of the last full solve.
  const MechanismGeometry& geometry() const noexcept { return solver_.geometry(); }
  /// As built, at the reference temperature, without load.
  const MechanismGeometry& built_geometry() const noexcept { return built_geometry_; }
  const ServoDrive& drive(int leg) const noexcept { return drives_[index(leg)]; }
  const WindModel& wind() const noexcept { return wind_; }
  /// The payload's reflected inertia added to each joint, kg m^2.
  const std::array<double, 3>& reflected_inertia_kg_m2() const noexcept { return reflected_; }
  std::uint64_t full_solves() const noexcept { return full_solves_; }

 private:
  static std::size_t index(int leg) noexcept {
    return static_cast<std::size_t>(leg < 0 ? 0 : (leg > 2 ? 2 : leg));
  }
  void accept(const ForwardResult& result) noexcept;
  void update_deflection() noexcept;
  void update_thermal() noexcept;
  void update_kinematics(const JointAngles& alpha) noexcept;
  JointAngles current_alpha() const noexcept;
  double drag() const noexcept;

  PhysicsParams physics_;
  PayloadParams payload_;
  std::int64_t step_ns_;
  MechanismGeometry built_geometry_;
  ThermalModel thermal_;
  std::array<double, 3> leg_temperature_c_{};
  std::int64_t next_thermal_ns_ = 0;
  ForwardSolver solver_;
  WindModel wind_;

  // Deflection under load: per-joint clearance, compliance; the offsets for the next solve.
  std::array<double, 3> clearance_m_{};
  bool deflects_ = false;
  LinkEndOffsets target_offsets_ = zero_vectors();
  std::array<Eigen::Vector3d, 3> joint_force_ = zero_vectors();
  Wrench gravity_wrench_;
  Wrench wind_wrench_per_drag_;  // per unit of rho C A v|v| / 2

  // Last good full solve and its linearisation.
  JointAngles solve_alpha_{};
  JointAngles solve_beta_{};
  PlatformPose solve_pose_;
  MechanismLinearisation linear_;
  std::array<double, 3> gravity_torque_{};
  std::array<double, 3> wind_torque_per_drag_{};  // joint torque per unit of rho C A v|v| / 2
  SolveStatus last_status_ = SolveStatus::ok;
  double last_rcond_ = 0.0;
  std::int64_t last_solve_ns_ = 0;
  int steps_since_solve_ = 0;
  std::uint64_t full_solves_ = 0;

  std::array<double, 3> reflected_{};
  std::array<ServoDrive, 3> drives_;
  std::array<int, 3> hard_stop_{};
  JointAngles beta_{};
  JointHistory history_;
  EventQueue events_;
  std::int64_t time_ns_ = 0;
};

}  // namespace zenith::plant
