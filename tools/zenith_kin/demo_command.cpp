#include "tools/zenith_kin/demo_command.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "controller/kinematics/estimator.hpp"
#include "controller/kinematics/inverse_kinematics.hpp"
#include "plant/kinematics/boresight.hpp"
#include "plant/kinematics/forward_solver.hpp"
#include "plant/kinematics/geometry_file.hpp"

namespace zenith::tools {

std::string run_demo_command(const std::string& plant_file, double drive_offset_deg, bool as_json) {
  const plant::GeometryConfig config =
      plant_file.empty() ? plant::GeometryConfig{} : plant::load_geometry_file(plant_file);
  plant::ForwardSolverConfig solver_config;
  solver_config.platform_separation_m = config.platform_separation_m;
  plant::ForwardSolver solver(config.geometry(), solver_config);
  const ctl::MountGeometry& mount = ctl::kDefaultMountGeometry;
  // Drive-side zero offsets the joint-space loop cannot see: +d, −d/2, +d/3 on legs 1..3.
  const double d = ctl::deg_to_rad(drive_offset_deg);
  const std::array<double, 3> drive_offset_rad = {d, -0.5 * d, d / 3.0};

  std::string text = fmt::format(
      "Overhead pass: azimuth 30° → over zenith → 210°, elevation 15°..90°..15°\n"
      "plant geometry: {}; drive zero offsets {:.3f}° {:.3f}° {:.3f}°\n\n"
      "{:>7} {:>7} | {:>8} {:>8} {:>8} | {:>8} {:>7} | {:>8} {:>7} | {:>10} {:>10}\n",
      plant_file.empty() ? "nominal" : plant_file, drive_offset_deg, -0.5 * drive_offset_deg,
      drive_offset_deg / 3.0, "cmd_az", "cmd_el", "alpha1", "alpha2", "alpha3", "true_az",
      "true_el", "est_az", "est_el", "joint_err°", "est_err°");
  nlohmann::json rows = nlohmann::json::array();
  double worst_joint = 0, worst_est = 0;
  for (int k = -15; k <= 15; ++k) {
    // Tilt from −75° to +75° along the 30°/210° great circle: passes exactly through zenith.
    const double tilt_deg = 5.0 * k;
    const ctl::Pointing cmd{ctl::deg_to_rad(tilt_deg < 0 ? 210.0 : 30.0),
                            ctl::deg_to_rad(90.0 - std::abs(tilt_deg))};
    ctl::JointAngles alpha{};
    const ctl::KinStatus status = ctl::solve_ik(mount, {}, cmd, alpha);
    if (status != ctl::KinStatus::kOk) {
      throw std::runtime_error(
          fmt::format("demo: IK failed at tilt {}°: {}", tilt_deg, ctl::to_string(status)));
    }
    plant::JointAngles real{};
    for (int i = 0; i < 3; ++i) real[i] = alpha[i] + drive_offset_rad[i];
    const plant::ForwardResult fk = solver.solve(real);
    if (fk.status != plant::SolveStatus::ok) {
      throw std::runtime_error(
          fmt::format("demo: plant solver at tilt {}°: {}", tilt_deg, plant::to_string(fk.status)));
    }
    const plant::Pointing truth = plant::true_boresight(solver.geometry(), fk.pose);
    ctl::PointingEstimate est;
    const ctl::KinStatus est_status =
        ctl::estimate_pointing(mount, {fk.beta_rad[0], fk.beta_rad[1], fk.beta_rad[2]}, est);
    if (est_status != ctl::KinStatus::kOk) {
      throw std::runtime_error(
          fmt::format("demo: estimator at tilt {}°: {}", tilt_deg, ctl::to_string(est_status)));
    }
    const ctl::Vec3 cmd_b = ctl::boresight_from_pointing(cmd);
    const double joint_err = ctl::rad_to_deg(ctl::great_circle_rad(cmd_b, truth.direction_base));
    const double est_err =
        ctl::rad_to_deg(ctl::great_circle_rad(est.boresight, truth.direction_base));
    worst_joint = std::max(worst_joint, joint_err);
    worst_est = std::max(worst_est, est_err);
    text += fmt::format(
        "{:7.2f} {:7.2f} | {:8.4f} {:8.4f} {:8.4f} | {:8.3f} {:7.3f} | {:8.3f} {:7.3f} | {:10.5f} "
        "{:10.5f}\n",
        ctl::rad_to_deg(cmd.az_rad), ctl::rad_to_deg(cmd.el_rad), ctl::rad_to_deg(alpha[0]),
        ctl::rad_to_deg(alpha[1]), ctl::rad_to_deg(alpha[2]), truth.azimuth_deg,
        truth.elevation_deg, ctl::rad_to_deg(est.pointing.az_rad),
        ctl::rad_to_deg(est.pointing.el_rad), joint_err, est_err);
    rows.push_back({{"cmd_az_deg", ctl::rad_to_deg(cmd.az_rad)},
                    {"cmd_el_deg", ctl::rad_to_deg(cmd.el_rad)},
                    {"true_az_deg", truth.azimuth_deg},
                    {"true_el_deg", truth.elevation_deg},
                    {"joint_space_error_deg", joint_err},
                    {"estimator_error_deg", est_err}});
  }
  text += fmt::format(
      "\nworst pointing error of the joint-space loop (command vs truth): {:.5f}°\n"
      "worst error of the patent's estimator (estimate vs truth):      {:.5f}°\n"
      "The workspace loop feeds the estimate back, so it removes the drive-side part of the first\n"
      "figure; what remains is the second, from geometry the estimator's symmetric model lacks.\n",
      worst_joint, worst_est);
  if (as_json) {
    return nlohmann::json{{"rows", rows},
                          {"worst_joint_space_error_deg", worst_joint},
                          {"worst_estimator_error_deg", worst_est}}
               .dump() +
           "\n";
  }
  return text;
}

}  // namespace zenith::tools
