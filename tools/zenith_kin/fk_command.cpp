#include "tools/zenith_kin/fk_command.hpp"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>

#include "plant/kinematics/boresight.hpp"
#include "plant/kinematics/forward_solver.hpp"
#include "plant/kinematics/geometry_file.hpp"

namespace zenith::tools {

std::string run_fk_command(const std::vector<double>& alpha_deg, const std::string& plant_file,
                           bool as_json) {
  constexpr double kDegToRad = std::numbers::pi / 180.0;
  plant::JointAngles alpha{};
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(alpha_deg[i])) {
      throw std::invalid_argument(fmt::format("A{}: expected a finite number of degrees", i + 1));
    }
    alpha[i] = alpha_deg[i] * kDegToRad;
  }
  const plant::GeometryConfig config =
      plant_file.empty() ? plant::GeometryConfig{} : plant::load_geometry_file(plant_file);
  plant::ForwardSolverConfig solver_config;
  solver_config.platform_separation_m = config.platform_separation_m;
  plant::ForwardSolver solver(config.geometry(), solver_config);
  // A cold start walks from the home pose to alpha, so the answer is on the physical branch.
  const plant::ForwardResult result = solver.solve(alpha);
  if (result.status != plant::SolveStatus::ok) {
    throw std::runtime_error(
        fmt::format("alpha {} {} {} deg: {} (residual {:.3g} m, rcond {:.3g}, branch {})",
                    alpha_deg[0], alpha_deg[1], alpha_deg[2], plant::to_string(result.status),
                    result.residual_norm_m, result.rcond, result.branch_ok ? "ok" : "flipped"));
  }
  const plant::Pointing p = plant::true_boresight(solver.geometry(), result.pose);
  const double b1 = result.beta_rad[0] / kDegToRad, b2 = result.beta_rad[1] / kDegToRad,
               b3 = result.beta_rad[2] / kDegToRad;
  if (as_json) {
    return nlohmann::json{
               {"az_deg", p.azimuth_deg}, {"el_deg", p.elevation_deg}, {"beta_deg", {b1, b2, b3}}}
               .dump() +
           "\n";
  }
  return fmt::format("az_deg {:.9f}\nel_deg {:.9f}\nbeta_deg {:.9f} {:.9f} {:.9f}\n", p.azimuth_deg,
                     p.elevation_deg, b1, b2, b3);
}

}  // namespace zenith::tools
