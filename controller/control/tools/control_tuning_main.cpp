// The closed-loop figures of docs/control-tuning.md, against the simple mount model.
//   zenith-control-tuning                        everything, with the default tuning
//   zenith-control-tuning --ki 15 --kp 0.1       the same with other gains
//   zenith-control-tuning --only scenarios       one section: scenarios, rest, response
// Deterministic: the same build gives the same figures.
#include <fmt/format.h>

#include <cstdlib>
#include <cstring>
#include <string_view>

#include "controller/control/scenarios.hpp"

using namespace zenith::ctl;

namespace {

double arg(int argc, char** argv, const char* name, double fallback) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], name) == 0) return std::atof(argv[i + 1]);
  }
  return fallback;
}

bool section(int argc, char** argv, std::string_view name) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--only") == 0) return name == argv[i + 1];
  }
  return true;
}

struct Plant {
  const char* name;
  SimpleMountModelParams params;
};

void print_scenarios(const ControlConfig& config, const SimpleMountModelParams& typical) {
  SimpleMountModelParams offsets = typical;
  offsets.drive_zero_offset_rad = {deg_to_rad(0.05), deg_to_rad(-0.03), deg_to_rad(0.02)};
  SimpleMountModelParams noisy = typical;
  noisy.beta_noise_rad = 2.9e-5;  // 0.3 LSB, the plant emulator's default
  SimpleMountModelParams type1 = offsets;
  type1.drive.velocity_feedforward = 0.0;
  const Plant plants[] = {{"typical", typical},
                          {"typical + drive offsets", offsets},
                          {"typical + beta noise", noisy},
                          {"offsets, no drive v-ff", type1}};
  fmt::print("\n## Scenarios (truth vs command; est = beta estimate vs truth)\n\n");
  fmt::print(
      "| plant | scenario | mode | rms deg | max deg | est rms deg | limited | reversals | "
      "target accel rms deg/s2 |\n");
  fmt::print("|---|---|---|---|---|---|---|---|---|\n");
  for (const Plant& plant : plants) {
    for (Scenario s : {Scenario::kHold, Scenario::kStep, Scenario::kRamp, Scenario::kPassNearZenith,
                       Scenario::kPassZenith}) {
      for (ControlMode mode : {ControlMode::kJoint, ControlMode::kWorkspace}) {
        const ScenarioResult r = run_scenario(s, mode, config, plant.params);
        fmt::print("| {} | {} | {} | {:.4f} | {:.4f} | {:.4f} | {} | {} | {:.2f} |\n", plant.name,
                   to_string(s), to_string(mode), rad_to_deg(r.stats.rms_error_rad()),
                   rad_to_deg(r.stats.max_error_rad), rad_to_deg(r.stats.rms_estimate_error_rad()),
                   r.stats.target_limited_cycles, r.stats.target_reversals,
                   rad_to_deg(r.stats.rms_target_accel_rad_s2()));
      }
    }
  }
}

void print_rest(const ControlConfig& config, const SimpleMountModelParams& typical) {
  fmt::print("\n## At rest, 48 poses, 45 s each after settling\n\n");
  fmt::print("| beta noise | poses still moving | target reversals | rms deg | max deg |\n");
  fmt::print("|---|---|---|---|---|\n");
  for (double noise : {0.0, 2.9e-5}) {
    SimpleMountModelParams p = typical;
    p.beta_noise_rad = noise;
    const RestSweepResult r = rest_sweep(config, p, 48);
    fmt::print("| {:.1f} LSB | {} / {} | {} | {:.4f} | {:.4f} |\n", noise / (kTwoPi / 65536.0),
               r.poses_moving, r.poses, r.target_reversals, rad_to_deg(r.rms_error_rad),
               rad_to_deg(r.max_error_rad));
  }
}

void print_response(const ControlConfig& config) {
  fmt::print("\n## Linear response to a drive-offset step (no backlash, no quantisation)\n\n");
  fmt::print("| ki 1/s | ki*T | tracking: to 50% / 10% (cycles), overshoot | ");
  fmt::print("at rest (filter on): to 50% / 10%, overshoot |\n|---|---|---|---|\n");
  for (double ki : {5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 40.0, 49.0}) {
    ControlConfig c = config;
    c.gains.ki_1_s = ki;
    const LinearResponse moving = linear_step_response(c, true);
    const LinearResponse rest = linear_step_response(c, false);
    fmt::print("| {:.0f} | {:.2f} | {} / {}, {:.1f}% | {} / {}, {:.1f}% |\n", ki, ki * 0.01,
               moving.cycles_to_half, moving.cycles_to_tenth, 100.0 * moving.overshoot,
               rest.cycles_to_half, rest.cycles_to_tenth, 100.0 * rest.overshoot);
  }
}

}  // namespace

int main(int argc, char** argv) {
  ControlConfig config;
  LoopGains& g = config.gains;
  g.kp = arg(argc, argv, "--kp", g.kp);
  g.ki_1_s = arg(argc, argv, "--ki", g.ki_1_s);
  g.rest_deadzone_rad =
      deg_to_rad(arg(argc, argv, "--deadzone-deg", rad_to_deg(g.rest_deadzone_rad)));
  g.rest_filter_s = arg(argc, argv, "--filter-s", g.rest_filter_s);
  g.velocity_feedforward_s = arg(argc, argv, "--vff-s", g.velocity_feedforward_s);
  SimpleMountModelParams typical;
  typical.drive.backlash_rad = deg_to_rad(arg(argc, argv, "--backlash-arcmin", 2.5) / 60.0);
  typical.drive.bandwidth_hz = arg(argc, argv, "--bandwidth-hz", typical.drive.bandwidth_hz);
  fmt::print("kp {} | ki {} /s | dead zone at rest {} deg | rest filter {} s | v-ff {} s | ", g.kp,
             g.ki_1_s, rad_to_deg(g.rest_deadzone_rad), g.rest_filter_s, g.velocity_feedforward_s);
  fmt::print("plant: backlash {} arcmin, drive bandwidth {} Hz, 16-bit beta\n",
             rad_to_deg(typical.drive.backlash_rad) * 60.0, typical.drive.bandwidth_hz);
  if (section(argc, argv, "scenarios")) print_scenarios(config, typical);
  if (section(argc, argv, "rest")) print_rest(config, typical);
  if (section(argc, argv, "response")) print_response(config);
  return EXIT_SUCCESS;
}
