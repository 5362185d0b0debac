// zenith-kin: the mount's kinematics on the command line, for engineers and for checking.
//   zenith-kin geometry | ik AZ EL | estimate B1 B2 B3 | fk A1 A2 A3 [--plant FILE]
//   zenith-kin map [--csv FILE] | scan | demo [--plant FILE]
// Angles in degrees. With --json every command prints exactly one JSON object on stdout.
// Bad input: a message on stderr and exit status 2.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>

#include "controller/kinematics/estimator.hpp"
#include "controller/kinematics/inverse_kinematics.hpp"
#include "tools/cli/parse_command_line.hpp"
#include "tools/zenith_kin/demo_command.hpp"
#include "tools/zenith_kin/fk_command.hpp"
#include "tools/zenith_kin/workspace_analysis.hpp"

namespace {

using namespace zenith;
using nlohmann::json;

constexpr int kExitBadInput = 2;

// Thrown for input the user must fix; main turns it into a message and exit status 2.
struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void require_finite(const char* what, double value) {
  if (!std::isfinite(value))
    throw BadInput(fmt::format("{}: expected a finite number of degrees", what));
}

void print(bool as_json, const json& object, const std::string& text) {
  if (as_json) {
    std::cout << object.dump() << "\n";
  } else {
    std::cout << text;
  }
}

int cmd_geometry(bool as_json) {
  const ctl::MountGeometry& g = ctl::kDefaultMountGeometry;
  print(as_json,
        {{"hinge_radius_m", g.hinge_radius_m},
         {"link_length_m", g.link_length_m},
         {"platform_separation_m", g.platform_separation_m}},
        fmt::format("hinge radius R        {:.6f} m\nlink length L         {:.6f} m\n"
                    "platform separation H {:.6f} m\nhome joint angle      {:.6f} deg\n",
                    g.hinge_radius_m, g.link_length_m, g.platform_separation_m,
                    ctl::rad_to_deg(ctl::home_joint_angle_rad(g))));
  return 0;
}

int cmd_ik(double az_deg, double el_deg, bool as_json) {
  require_finite("AZ_DEG", az_deg);
  require_finite("EL_DEG", el_deg);
  if (el_deg > 90.0 || el_deg < -90.0) {
    throw BadInput(fmt::format("EL_DEG: {} is outside [-90, 90]", el_deg));
  }
  const ctl::WorkspaceLimits limits;
  ctl::JointAngles alpha{};
  ctl::WorkspaceMargins margins;
  const ctl::Pointing p{ctl::wrap_two_pi(ctl::deg_to_rad(az_deg)), ctl::deg_to_rad(el_deg)};
  const ctl::KinStatus status =
      ctl::solve_ik(ctl::kDefaultMountGeometry, limits, p, alpha, &margins);
  if (status != ctl::KinStatus::kOk) {
    std::string detail;
    if (status == ctl::KinStatus::kBelowElevationLimit) {
      detail = fmt::format(" (limit {} deg)", ctl::rad_to_deg(limits.min_elevation_rad));
    } else if (status == ctl::KinStatus::kIllConditioned) {
      detail = fmt::format(
          " (leg transmission {:.3f}, limit {:.3f}; middle-joint radius {:.4f} m, limit {:.4f} m;"
          " condition {:.1f}, limit {:.1f})",
          margins.min_leg_transmission(), limits.min_leg_transmission,
          margins.min_middle_radius_m(), limits.min_middle_radius_m, margins.condition,
          limits.max_condition);
    }
    throw BadInput(
        fmt::format("az {} deg, el {} deg: {}{}", az_deg, el_deg, ctl::to_string(status), detail));
  }
  const json deg = {ctl::rad_to_deg(alpha[0]), ctl::rad_to_deg(alpha[1]),
                    ctl::rad_to_deg(alpha[2])};
  print(as_json, {{"alpha_deg", deg}},
        fmt::format("alpha_deg {:.9f} {:.9f} {:.9f}\n", ctl::rad_to_deg(alpha[0]),
                    ctl::rad_to_deg(alpha[1]), ctl::rad_to_deg(alpha[2])));
  return 0;
}

int cmd_estimate(const std::vector<double>& beta_deg, bool as_json) {
  ctl::JointAngles beta{};
  for (int i = 0; i < 3; ++i) {
    require_finite(fmt::format("B{}", i + 1).c_str(), beta_deg[i]);
    beta[i] = ctl::deg_to_rad(beta_deg[i]);
  }
  ctl::PointingEstimate est;
  const ctl::KinStatus status = ctl::estimate_pointing(ctl::kDefaultMountGeometry, beta, est);
  if (status != ctl::KinStatus::kOk) {
    throw BadInput(
        fmt::format("beta {} deg: {}", fmt::join(beta_deg, " "), ctl::to_string(status)));
  }
  const double az = ctl::rad_to_deg(est.pointing.az_rad), el = ctl::rad_to_deg(est.pointing.el_rad);
  print(as_json, {{"az_deg", az}, {"el_deg", el}},
        fmt::format("az_deg {:.9f}\nel_deg {:.9f}\n", az, el));
  return 0;
}

int cmd_map(const std::string& csv_path, double step_deg) {
  if (!(step_deg > 0.0 && step_deg <= 30.0)) throw BadInput("--step-deg: expected (0, 30]");
  const auto map = tools::map_workspace(ctl::kDefaultMountGeometry, {}, step_deg, 0.0, step_deg);
  std::ofstream file;
  if (!csv_path.empty()) {
    file.open(csv_path);
    if (!file) throw BadInput(fmt::format("--csv {}: cannot open for writing", csv_path));
  }
  std::ostream& out = csv_path.empty() ? std::cout : file;
  out << "az_deg,el_deg,status,reachable,min_leg_transmission,min_middle_radius_m,condition,"
         "forward_rcond,hinge_clearance_m,encoder_gain\n";
  for (const auto& p : map) {
    out << fmt::format("{},{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n", p.az_deg,
                       p.el_deg, static_cast<int>(p.status), p.reachable ? 1 : 0,
                       p.margins.min_leg_transmission(), p.margins.min_middle_radius_m(),
                       p.margins.condition, p.margins.forward_rcond, p.hinge_clearance_m,
                       p.encoder_gain);
  }
  return 0;
}

int cmd_scan(bool as_json, double el_min_deg, double r_min, double h_min, int top) {
  if (!(h_min > 0.0 && h_min < 0.9)) throw BadInput("--h-min: expected H/2L in (0, 0.9)");
  if (!(r_min > 0.0 && r_min < 1.6)) throw BadInput("--r-min: expected R/L in (0, 1.6)");
  const auto candidates = tools::scan_designs(ctl::kDefaultMountGeometry.link_length_m, r_min, 1.60,
                                              0.025, h_min, 0.90, 0.025, el_min_deg);
  json list = json::array();
  std::string text = fmt::format(
      "{:>6} {:>7} {:>8} {:>8} {:>7} {:>7} {:>8} {:>8} {:>8} {:>8} {:>8}\n", "R/L", "H/2L", "R_m",
      "H_m", "score", "min_tr", "min_rad", "max_cond", "min_fwd", "min_clr", "enc_gain");
  for (int i = 0; i < top && i < static_cast<int>(candidates.size()); ++i) {
    const auto& c = candidates[i];
    const auto& s = c.summary;
    list.push_back({{"hinge_radius_m", c.geometry.hinge_radius_m},
                    {"link_length_m", c.geometry.link_length_m},
                    {"platform_separation_m", c.geometry.platform_separation_m},
                    {"score", s.score},
                    {"min_leg_transmission", s.min_leg_transmission},
                    {"min_middle_radius_m", s.min_middle_radius_m},
                    {"max_condition", s.max_condition},
                    {"min_forward_rcond", s.min_forward_rcond},
                    {"min_hinge_clearance_m", s.min_hinge_clearance_m},
                    {"max_encoder_gain", s.max_encoder_gain}});
    text += fmt::format(
        "{:6.3f} {:7.4f} {:8.4f} {:8.4f} {:7.4f} {:7.4f} {:8.4f} {:8.2f} {:8.4f} {:8.4f} {:8.2f}\n",
        c.geometry.hinge_radius_m / c.geometry.link_length_m,
        c.geometry.platform_separation_m / (2 * c.geometry.link_length_m),
        c.geometry.hinge_radius_m, c.geometry.platform_separation_m, s.score,
        s.min_leg_transmission, s.min_middle_radius_m, s.max_condition, s.min_forward_rcond,
        s.min_hinge_clearance_m, s.max_encoder_gain);
  }
  // The default geometry, evaluated the same way, for comparison.
  const auto def = tools::scan_designs(
      ctl::kDefaultMountGeometry.link_length_m,
      ctl::kDefaultMountGeometry.hinge_radius_m / ctl::kDefaultMountGeometry.link_length_m,
      ctl::kDefaultMountGeometry.hinge_radius_m / ctl::kDefaultMountGeometry.link_length_m, 1.0,
      ctl::kDefaultMountGeometry.platform_separation_m /
          (2 * ctl::kDefaultMountGeometry.link_length_m),
      ctl::kDefaultMountGeometry.platform_separation_m /
          (2 * ctl::kDefaultMountGeometry.link_length_m),
      1.0, el_min_deg)[0];
  text += fmt::format(
      "default: score {:.4f} min_tr {:.4f} min_rad {:.4f} m max_cond {:.2f} min_fwd {:.4f} "
      "min_clr {:.4f} m enc_gain {:.2f}\n",
      def.summary.score, def.summary.min_leg_transmission, def.summary.min_middle_radius_m,
      def.summary.max_condition, def.summary.min_forward_rcond, def.summary.min_hinge_clearance_m,
      def.summary.max_encoder_gain);
  print(as_json,
        {{"el_min_deg", el_min_deg}, {"candidates", list}, {"default_score", def.summary.score}},
        text);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"zenith-kin: kinematics of the 3RSR mount (angles in degrees)"};
  app.require_subcommand(1);
  bool as_json = false;
  app.add_flag("--json", as_json, "print exactly one JSON object on stdout");

  auto* geometry = app.add_subcommand("geometry", "the default mount geometry");

  double az = 0, el = 0;
  auto* ik = app.add_subcommand("ik", "controller IK: joint angles alpha for a pointing");
  ik->add_option("AZ_DEG", az, "azimuth, degrees from x towards y")->required();
  ik->add_option("EL_DEG", el, "elevation, degrees")->required();

  std::vector<double> beta;
  auto* estimate = app.add_subcommand("estimate", "patent estimator: pointing from beta");
  estimate->add_option("B", beta, "beta1 beta2 beta3, degrees")->required()->expected(3);

  std::vector<double> alpha;
  std::string plant_file;
  auto* fk = app.add_subcommand("fk", "plant forward solver: pointing and beta from alpha");
  fk->add_option("A", alpha, "alpha1 alpha2 alpha3, degrees")->required()->expected(3);
  fk->add_option("--plant", plant_file, "plant geometry file (YAML) with mechanical errors");

  std::string csv;
  double step = 2.0;
  auto* map = app.add_subcommand("map", "margins over the workspace as CSV");
  map->add_option("--csv", csv, "write to this file instead of stdout");
  map->add_option("--step-deg", step, "grid step in azimuth and elevation")->capture_default_str();

  double el_min = 10.0;
  int top = 10;
  double h_min = 0.05;
  double r_min = 1.0 / 3.0;
  auto* scan = app.add_subcommand("scan", "design scan over R/L and H/2L");
  scan->add_option("--el-min-deg", el_min, "lowest required elevation")->capture_default_str();
  scan->add_option("--h-min", h_min, "smallest H/2L considered")->capture_default_str();
  scan->add_option("--r-min", r_min, "smallest R/L considered (room for hinges and drives)")
      ->capture_default_str();
  scan->add_option("--top", top, "how many candidates to print")->capture_default_str();

  std::string demo_plant;
  double demo_offset = 0.05;
  auto* demo = app.add_subcommand("demo", "an overhead pass: joint-space vs workspace view");
  demo->add_option("--plant", demo_plant, "plant geometry file (YAML) with mechanical errors");
  demo->add_option("--drive-offset-deg", demo_offset, "drive-side zero offset scale")
      ->capture_default_str();

  for (auto* sub : {geometry, ik, estimate, fk, map, scan, demo}) {
    sub->add_flag("--json", as_json, "print exactly one JSON object on stdout");
  }

  if (const auto exit = zenith::cli::parse_command_line(app, argc, argv, "zenith-kin")) {
    return *exit;
  }

  try {
    if (*geometry) return cmd_geometry(as_json);
    if (*ik) return cmd_ik(az, el, as_json);
    if (*estimate) return cmd_estimate(beta, as_json);
    if (*fk) {
      const std::string out = tools::run_fk_command(alpha, plant_file, as_json);
      std::cout << out;
      return 0;
    }
    if (*map) return cmd_map(csv, step);
    if (*demo) {
      if (!std::isfinite(demo_offset) || std::abs(demo_offset) > 5.0) {
        throw BadInput("--drive-offset-deg: expected a finite value within ±5");
      }
      std::cout << tools::run_demo_command(demo_plant, demo_offset, as_json);
      return 0;
    }
    if (*scan) return cmd_scan(as_json, el_min, r_min, h_min, top);
  } catch (const std::exception& e) {
    std::cerr << "zenith-kin " << app.get_subcommands().front()->get_name() << ": " << e.what()
              << "\n";
    return kExitBadInput;
  }
  return kExitBadInput;
}
