// Drives + mechanism + loads, stepped in virtual time (see the header).
#include "plant/physics/plant_physics.hpp"

#include <fmt/format.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "plant/physics/assembly_draw.hpp"
#include "plant/physics/mount_deflection.hpp"

namespace zenith::plant {
namespace {

JointAngles initial_alpha(const PhysicsParams& physics, const ForwardSolver& solver) {
  const double a = std::isnan(physics.initial_joint_rad) ? solver.home_joint_angle_rad()
                                                         : physics.initial_joint_rad;
  return {a, a, a};
}

// Loads of the pose (the wind's per unit of drag) and their joint torques through its
// linearisation.
void loads_at(const PayloadParams& payload, const WindParams& wind, const PlatformPose& pose,
              const MechanismLinearisation& lin, Wrench& gravity, Wrench& wind_per_drag,
              std::array<double, 3>& gravity_torque, std::array<double, 3>& wind_torque_per_drag) {
  gravity = gravity_wrench(payload, pose);
  const Eigen::Vector3d tg = joint_torques_Nm(lin.pose_rate, gravity.force_N, gravity.moment_Nm);
  const Eigen::Vector3d dir(std::cos(wind.direction_rad), std::sin(wind.direction_rad), 0.0);
  wind_per_drag = point_force_wrench(pose, wind.centre_of_pressure_upper_m, dir);
  const Eigen::Vector3d tw =
      joint_torques_Nm(lin.pose_rate, wind_per_drag.force_N, wind_per_drag.moment_Nm);
  for (std::size_t i = 0; i < 3; ++i) {
    gravity_torque[i] = tg[static_cast<Eigen::Index>(i)];
    wind_torque_per_drag[i] = tw[static_cast<Eigen::Index>(i)];
  }
}

// The geometry at the temperatures of t.
MechanismGeometry expanded(const MechanismGeometry& built, const ThermalModel& thermal,
                           const std::array<double, 3>& leg_c) noexcept {
  if (!thermal.active()) return built;
  return built.thermally_expanded(thermal.link_factors(leg_c), thermal.platform_factors(leg_c));
}

}  // namespace

PlantPhysics::PlantPhysics(const PlantParams& params, const MechanismGeometry& geometry,
                           const ForwardSolverConfig& solver_config)
    : physics_((validate(params), params.physics)),
      payload_(params.loads.payload),
      step_ns_(params.physics.step_ns),
      built_geometry_(geometry),
      thermal_(params.loads.thermal),
      leg_temperature_c_(thermal_.leg_temperatures_c(0)),
      next_thermal_ns_(thermal_.update_period_ns()),
      solver_(expanded(built_geometry_, thermal_, leg_temperature_c_), solver_config),
      wind_(params.loads.wind, params.physics.step_ns,
            plant_stream_seed(params, PlantStream::wind)),
      clearance_m_(params.physics.joint_clearance.radial_m),
      deflects_(
          std::any_of(clearance_m_.begin(), clearance_m_.end(), [](double c) { return c > 0.0; }) ||
          params.physics.compliance.link_bending_m_per_N > 0.0 ||
          params.physics.compliance.link_axial_m_per_N > 0.0),
      // The drives need the initial pose's loads: solved here, before they are built.
      drives_([&] {
        const JointAngles alpha = initial_alpha(physics_, solver_);
        for (std::size_t i = 0; i < 3; ++i) {
          const DriveParams& d = params.drives[i];
          if (!(alpha[i] >= d.min_joint_rad && alpha[i] <= d.max_joint_rad)) {
            throw std::invalid_argument(fmt::format(
                "PlantPhysics: the initial joint angle {} rad is outside drive {}'s end stops "
                "[{}, {}] rad",
                alpha[i], i + 1, d.min_joint_rad, d.max_joint_rad));
          }
        }
        // Solved again with the middle joints' offsets under the load, so that they settle on
        // the load of the pose they give.
        for (int round = 0; round < (deflects_ ? 3 : 1); ++round) {
          const ForwardResult r = solver_.solve(alpha, target_offsets_);
          if (r.status != SolveStatus::ok) {
            throw std::invalid_argument(
                fmt::format("PlantPhysics: the initial pose (alpha {} rad) does not solve: {}",
                            alpha[0], to_string(r.status)));
          }
          accept(r);
        }
        const Matrix6d inertia = spatial_inertia_about_c(payload_, solve_pose_);
        const Eigen::Matrix3d joint_inertia =
            linear_.pose_rate.transpose() * inertia * linear_.pose_rate;
        for (std::size_t i = 0; i < 3; ++i) {
          reflected_[i] = joint_inertia(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i));
        }
        const auto make = [&](std::size_t i) {
          return ServoDrive(params.drives[i], params.sensors.motor[i],
                            params.drives[i].joint_inertia_kg_m2 + reflected_[i], alpha[i],
                            params.physics.step_ns, params.physics.substeps);
        };
        return std::array<ServoDrive, 3>{make(0), make(1), make(2)};
      }()) {
  const double d = drag();
  for (std::size_t i = 0; i < 3; ++i) {
    drives_[i].settle(solve_alpha_[i], gravity_torque_[i] + d * wind_torque_per_drag_[i]);
  }
  beta_ = solve_beta_;
  history_.push(time_ns_, beta_);
}

void PlantPhysics::accept(const ForwardResult& result) noexcept {
  solve_alpha_ = result.solved_alpha_rad;
  solve_beta_ = result.beta_rad;
  solve_pose_ = result.pose;
  linear_ = linearise(solver_.geometry(), solve_alpha_, solve_pose_, solve_beta_);
  loads_at(payload_, wind_.params(), solve_pose_, linear_, gravity_wrench_, wind_wrench_per_drag_,
           gravity_torque_, wind_torque_per_drag_);
  last_rcond_ = result.rcond;
  update_deflection();
}

double PlantPhysics::drag() const noexcept {
  const double v = wind_.speed_m_s();
  return wind_.drag_factor() * v * std::abs(v);
}

void PlantPhysics::update_deflection() noexcept {
  const double d = drag();
  joint_force_ =
      middle_joint_forces_N(linear_, gravity_wrench_.force_N + d * wind_wrench_per_drag_.force_N,
                            gravity_wrench_.moment_Nm + d * wind_wrench_per_drag_.moment_Nm);
  if (!deflects_) return;
  target_offsets_ =
      middle_joint_offsets_m(solver_.geometry(), solve_alpha_, linear_, joint_force_, clearance_m_,
                             physics_.joint_clearance.contact_force_N, physics_.compliance);
}

void PlantPhysics::update_thermal() noexcept {
  next_thermal_ns_ += thermal_.update_period_ns();
  const std::array<double, 3> leg_c = thermal_.leg_temperatures_c(time_ns_);
  if (leg_c == leg_temperature_c_) return;
  leg_temperature_c_ = leg_c;
  MechanismGeometry g = expanded(built_geometry_, thermal_, leg_c);
  g.set_link_end_offsets(solver_.geometry().link_end_offsets());
  // A failure here (the legs cannot close at the new temperatures) shows at the next full solve,
  // which the kinematics run as usual.
  if (solver_.set_geometry(g) == SolveStatus::ok && last_status_ == SolveStatus::ok) {
    accept(solver_.last_good());
  }
}

void PlantPhysics::set_demand(int leg, const DriveDemand& demand) noexcept {
  if (leg >= 0 && leg < 3) drives_[static_cast<std::size_t>(leg)].set_demand(demand);
}

void PlantPhysics::set_drive_faults(int leg, const DriveFaults& faults) noexcept {
  if (leg >= 0 && leg < 3) drives_[static_cast<std::size_t>(leg)].set_faults(faults);
}

JointAngles PlantPhysics::current_alpha() const noexcept {
  return {drives_[0].train().joint_rad(), drives_[1].train().joint_rad(),
          drives_[2].train().joint_rad()};
}

void PlantPhysics::update_kinematics(const JointAngles& alpha) noexcept {
  ++steps_since_solve_;
  double moved = 0.0;
  for (std::size_t i = 0; i < 3; ++i) moved = std::max(moved, std::abs(alpha[i] - solve_alpha_[i]));
  const bool ok = last_status_ == SolveStatus::ok;
  const bool due = steps_since_solve_ >= physics_.kinematics_every_steps ||
                   (ok && moved > physics_.linearisation_limit_rad);
  if (due) {
    const ForwardResult r = solver_.solve(alpha, target_offsets_);
    ++full_solves_;
    steps_since_solve_ = 0;
    last_solve_ns_ = time_ns_;
    if (r.status == SolveStatus::ok) {
      accept(r);
      if (!ok) events_.push({time_ns_, PlantEventKind::solver_recovered, -1, r.status, r.rcond});
    } else {
      last_rcond_ = r.rcond;
      // One event per excursion (the status may alternate between failure kinds on retries;
      // the truth carries the current one).
      if (ok) events_.push({time_ns_, PlantEventKind::solver_failed, -1, r.status, r.rcond});
    }
    last_status_ = r.status;
  }
  if (last_status_ == SolveStatus::ok) {
    const Eigen::Vector3d da(alpha[0] - solve_alpha_[0], alpha[1] - solve_alpha_[1],
                             alpha[2] - solve_alpha_[2]);
    const Eigen::Vector3d db = linear_.beta_rate * da;
    for (std::size_t i = 0; i < 3; ++i)
      beta_[i] = solve_beta_[i] + db[static_cast<Eigen::Index>(i)];
  } else {
    beta_ = solve_beta_;  // hold the last good
  }
}

void PlantPhysics::step() noexcept {
  (void)wind_.step(time_ns_);
  const double d = drag();
  for (std::size_t i = 0; i < 3; ++i) {
    drives_[i].set_external_torque(gravity_torque_[i] + d * wind_torque_per_drag_[i]);
    drives_[i].step();
  }
  time_ns_ += step_ns_;
  if (thermal_.active() && time_ns_ >= next_thermal_ns_) update_thermal();
  update_kinematics(current_alpha());
  history_.push(time_ns_, beta_);
  for (std::size_t i = 0; i < 3; ++i) {
    const int stop = drives_[i].train().hard_stop();
    if (stop != hard_stop_[i]) {
      events_.push({time_ns_,
                    stop != 0 ? PlantEventKind::hard_stop_hit : PlantEventKind::hard_stop_left,
                    static_cast<int>(i), SolveStatus::ok, drives_[i].train().joint_rad()});
      hard_stop_[i] = stop;
    }
  }
}

void PlantPhysics::advance_to(std::int64_t t_ns) noexcept {
  while (time_ns_ < t_ns) step();
}

DriveFeedback PlantPhysics::feedback(int leg) const noexcept { return drive(leg).feedback(); }

DriveTruth PlantPhysics::drive_truth(int leg) const noexcept { return drive(leg).truth(); }

MechanismTruth PlantPhysics::truth() const noexcept {
  MechanismTruth t;
  t.time_ns = time_ns_;
  t.alpha_rad = current_alpha();
  t.beta_rad = beta_;
  t.pose = solve_pose_;
  t.pose_valid = last_status_ == SolveStatus::ok;
  if (t.pose_valid) {
    // First-order update from the last solve, then one Newton step on the loop closure: the
    // update's error is second order in alpha - alpha_s, the corrected one fourth order.
    const Eigen::Vector3d da(t.alpha_rad[0] - solve_alpha_[0], t.alpha_rad[1] - solve_alpha_[1],
                             t.alpha_rad[2] - solve_alpha_[2]);
    apply_pose_increment(t.pose, linear_.pose_rate * da);
    const LoopClosure lc = evaluate_loop_closure(solver_.geometry(), t.alpha_rad, t.pose);
    const Vector6d correction = -Eigen::PartialPivLU<Matrix6d>(lc.jacobian).solve(lc.residual_m);
    if (correction.allFinite()) apply_pose_increment(t.pose, correction);
  }
  const double d = drag();
  // The reflector turns on the platform under the load's moment (held from the last solve for
  // gravity, at this step's speed for the wind).
  t.reflector_rotation_rad = reflector_rotation_rad(
      physics_.compliance, gravity_wrench_.moment_Nm + d * wind_wrench_per_drag_.moment_Nm);
  t.boresight =
      pointing_of(turned(boresight_base(solver_.geometry(), t.pose), t.reflector_rotation_rad));
  t.solver_status = last_status_;
  t.solver_rcond = last_rcond_;
  t.last_solve_ns = last_solve_ns_;
  for (std::size_t i = 0; i < 3; ++i) {
    t.gravity_torque_Nm[i] = gravity_torque_[i];
    t.wind_torque_Nm[i] = d * wind_torque_per_drag_[i];
  }
  t.wind_speed_m_s = wind_.speed_m_s();
  t.joint_force_N = joint_force_;
  t.link_end_offset_m = solver_.geometry().link_end_offsets();
  t.leg_temperature_c = leg_temperature_c_;
  return t;
}

}  // namespace zenith::plant
