// The overhead pass of zenith_acu_process_test (OverheadPassThroughZenith) in one process, in
// virtual time, deterministic: the ACU core against the plant core (plant/core/, over
// controller/acu/test/in_process_plant.hpp's link), typical drive side, ideal geometry
// (the process test's plant.yaml), seed 1. Prints the pointing error over culmination ± 20 s
// (true boresight at each SYNC against the commanded one), the bursts above a threshold, and on
// request where the squared error comes from, when each leg's target, joint and gear flank
// reversed, the joints' loads, and a per-cycle trace (targets, joints, shaft torques, β errors,
// the gears' twist as the plant has it and as α_actual − β measures it).
//
//   zenith-acu-pass-tuning                         defaults, workspace mode
//   zenith-acu-pass-tuning --mode joint
//   zenith-acu-pass-tuning --config acu.yaml       an ACU config file (docs/acu-config.md)
//   zenith-acu-pass-tuning --ki 20 --kp 0.1 --max-accel-deg-s2 40 --lead-ms 20
//   zenith-acu-pass-tuning --trace-from 40.5 --trace-to 43   per-cycle trace (seconds)
//   zenith-acu-pass-tuning --burst-deg 0.02 --reversals --loads --energy
//   zenith-acu-pass-tuning --seed 2                  another draw of wind turbulence and noise
//   zenith-acu-pass-tuning --plant-yaml "loads: {wind: {mean_speed_m_s: 0}}"   more plant.yaml
//
// The harness's link delay (130 µs each way, fixed) differs from the built-in bus's, so the
// figures differ somewhat from the process test's.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "controller/acu/test/in_process_plant.hpp"
#include "controller/config/acu_config.hpp"
#include "controller/control/beta_samples.hpp"
#include "controller/control/overhead_pass.hpp"
#include "controller/control/site_frame.hpp"
#include "plant/core/plant_setup.hpp"

using namespace zenith;
using namespace zenith::ctl;
using ctl::testing::InProcessPlant;
using ctl::testing::kMs;
using ctl::testing::kSec;

namespace {

const char* find_arg(int argc, char** argv, const char* name) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], name) == 0) return argv[i + 1];
  }
  return nullptr;
}
double arg(int argc, char** argv, const char* name, double fallback) {
  const char* v = find_arg(argc, argv, name);
  return v != nullptr ? std::atof(v) : fallback;
}
bool flag(int argc, char** argv, const char* name) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], name) == 0) return true;
  }
  return false;
}

double deg(double rad) { return rad * 180.0 / kPi; }
double angle_deg(const Vec3& a, const Vec3& b) {
  return deg(std::atan2(a.cross(b).norm(), a.dot(b)));
}

constexpr const char* kPlantYaml =
    "profile: typical\n"
    "physics: {geometry_draw: {max_fraction: 0}}\n"
    "sensors: {zero_offset_draw: {max_fraction: 0}}\n";

int sign(double v, double eps) { return v > eps ? 1 : (v < -eps ? -1 : 0); }

std::string flag_text(const ControlFlags& f) {
  std::string s;
  if (f.rate_limited) s += "R";
  if (f.accel_limited) s += "A";
  if (f.workspace_limited) s += "W";
  if (f.joint_limited) s += "J";
  if (f.integrator_clamped) s += "I";
  if (f.estimate_invalid) s += "E";
  return s.empty() ? "-" : s;
}

/// One cycle's record.
struct Cycle {
  double t_s = 0;  ///< from the plant's power-on
  double err_deg = 0, est_err_deg = 0;
  ControlFlags flags;
  std::array<double, 3> target_v{}, target_a{}, joint_v{}, shaft_torque{}, twist{};
  std::array<double, 3> measured_twist{};
  std::array<double, 3> beta_err{};         ///< age-compensated β − true β at the SYNC, rad
  std::array<double, 3> gravity{}, wind{};  ///< external torques on the joints, N m
  Vec2 correction = Vec2::Zero();
  Vec2 error = Vec2::Zero();
};

// The ACU configuration: defaults or --config, with the command line's overrides.
AcuConfig tuned_config(int argc, char** argv) {
  AcuConfig acu = default_acu_config();
  if (const char* path = find_arg(argc, argv, "--config")) acu = load_acu_config(path);
  ControlConfig& cc = acu.control;
  if (const char* m = find_arg(argc, argv, "--mode")) {
    acu.loop.initial_mode =
        std::string_view(m) == "joint" ? ControlMode::kJoint : ControlMode::kWorkspace;
  }
  cc.gains.ki_1_s = arg(argc, argv, "--ki", cc.gains.ki_1_s);
  cc.gains.kp = arg(argc, argv, "--kp", cc.gains.kp);
  cc.joints.max_accel_rad_s2 =
      deg_to_rad(arg(argc, argv, "--max-accel-deg-s2", rad_to_deg(cc.joints.max_accel_rad_s2)));
  cc.joints.max_rate_rad_s =
      deg_to_rad(arg(argc, argv, "--max-rate-deg-s", rad_to_deg(cc.joints.max_rate_rad_s)));
  cc.target_lead_ns = std::llround(
      arg(argc, argv, "--lead-ms", 1e-6 * static_cast<double>(cc.target_lead_ns)) * 1e6);
  cc.beta_latency_ns = std::llround(
      arg(argc, argv, "--beta-latency-ms", 1e-6 * static_cast<double>(cc.beta_latency_ns)) * 1e6);
  return acu;
}

// The process test's plant.yaml with --plant-yaml appended, and --seed.
plant::PlantSetup plant_setup(int argc, char** argv) {
  const double seed = arg(argc, argv, "--seed", 1.0);
  std::string plant_yaml = kPlantYaml;
  if (const char* extra = find_arg(argc, argv, "--plant-yaml"))
    plant_yaml += std::string(extra) + "\n";
  plant::PlantSetup setup = plant::parse_plant_setup_string(plant_yaml, "<pass tuning>");
  setup.params.physics.seed = static_cast<std::uint64_t>(seed);
  return setup;
}

// Builds each cycle's record from the ACU's outputs and the plant's truth; keeps what the rates
// need from the cycle before.
class CycleRecorder {
 public:
  CycleRecorder(const ControlConfig& control, double period_s, std::int64_t t0_ns)
      : control_(control), period_s_(period_s), t0_ns_(t0_ns) {}

  Cycle record(const AcuCore& core, const plant::MechanismTruth& truth,
               const std::array<plant::DriveTruth, 3>& dt) {
    const Vec3 true_boresight = truth.boresight.direction_base;
    const ControlOutputs& o = core.outputs();
    const ControlInputs& in = core.inputs();
    Cycle c;
    c.t_s = static_cast<double>(core.sync_ns() - t0_ns_) * 1e-9;
    c.err_deg = angle_deg(true_boresight, o.commanded.boresight);
    c.est_err_deg =
        o.flags.estimate_invalid ? std::nan("") : angle_deg(true_boresight, o.beta_estimate);
    c.flags = o.flags;
    c.correction = o.correction_rad;
    c.error = o.pointing_error_rad;
    JointAngles rate{};
    for (int j = 0; j < 3; ++j) {
      const auto i = static_cast<std::size_t>(j);
      c.target_v[i] = o.target_velocity_rad_s[j];
      c.target_a[i] = have_last_ ? (o.target_velocity_rad_s[j] - last_tv_[i]) / period_s_ : 0.0;
      c.joint_v[i] = dt[i].joint_velocity_rad_s;
      c.shaft_torque[i] = dt[i].shaft_torque_Nm;
      c.twist[i] = dt[i].motor_joint_rad - dt[i].joint_rad;
      c.gravity[i] = truth.gravity_torque_Nm[i];
      c.wind[i] = truth.wind_torque_Nm[i];
      rate[j] = have_last_ ? (in.alpha_actual_rad[j] - last_alpha_[i]) / period_s_ : 0.0;
    }
    const CompensatedBeta cb = compensate_beta_age(
        in.beta, rate, in.sync_ns, control_.beta_latency_ns, control_.max_beta_age_ns);
    for (int j = 0; j < 3; ++j) {
      const auto i = static_cast<std::size_t>(j);
      c.beta_err[i] = cb.beta_rad[j] - truth.beta_rad[j];
      c.measured_twist[i] = in.alpha_actual_rad[j] - cb.beta_rad[j];
      last_alpha_[i] = in.alpha_actual_rad[j];
      last_tv_[i] = o.target_velocity_rad_s[j];
    }
    have_last_ = true;
    return c;
  }

 private:
  const ControlConfig& control_;
  double period_s_;
  std::int64_t t0_ns_;
  std::array<double, 3> last_alpha_{}, last_tv_{};
  bool have_last_ = false;
};

// One cycle with the pass's table handed to the loop; false (with the reason on stderr) when it
// is refused or not applied.
bool cycle_with_table(InProcessPlant& plant, const AcuCore& core,
                      const ProgramTrackCommand& table) {
  LoopCommand c;
  c.action = LoopAction::kLaw;
  c.prepared = ControlLaw::prepare(core.config().control, table, validation_state(core.phase()),
                                   core.sync_ns(), core.outputs().commanded.boresight);
  if (!c.prepared.result.accepted) {
    fmt::print(stderr, "table refused: {}\n", c.prepared.result.reason);
    return false;
  }
  const std::optional<CommandResult> r = plant.cycle(&c);
  if (r && r->outcome != CommandOutcome::kApplied) {
    fmt::print(stderr, "table not applied: {}\n", r->reason);
    return false;
  }
  return true;
}

// Runs the overhead pass, one record per cycle into log; the exit status (1: it could not run).
int fly_pass(const AcuConfig& acu, AcuCore& core, InProcessPlant& plant, std::vector<Cycle>& log) {
  plant.power_on();
  plant.start_core();
  const std::int64_t t0 = plant.now();
  if (!plant.run_cycles_until([&] { return core.phase() == AcuPhase::kHolding; }, 200)) {
    fmt::print(stderr, "did not reach holding: {}\n", to_string(core.phase()));
    return 1;
  }
  // The process test's schedule, relative to the plant's power-on: the table at 1.1 s.
  OverheadPass pass;
  pass.max_elevation_rad = deg_to_rad(89.9);
  pass.culmination_ns = t0 + 40 * kSec;
  const ProgramTrackCommand table = pass_table(pass, t0 + 10 * kSec, t0 + 70 * kSec, 1 * kSec);

  plant::PlantPhysics& physics = plant.model().physics();
  const std::int64_t period = acu.loop.cycle_ns;
  CycleRecorder recorder(acu.control, 1e-9 * static_cast<double>(period), t0);
  bool commanded = false;
  while (plant.last_sync_ns() + period <= t0 + 70 * kSec) {
    const std::int64_t sync = plant.last_sync_ns() + period;
    plant.idle_until(sync);
    while (physics.time_ns() < sync - t0) physics.step();
    const plant::MechanismTruth truth = physics.truth();
    std::array<plant::DriveTruth, 3> dt;
    for (int leg = 0; leg < 3; ++leg) dt[static_cast<std::size_t>(leg)] = physics.drive_truth(leg);

    if (!commanded && sync >= t0 + 1100 * kMs) {
      if (!cycle_with_table(plant, core, table)) return 1;
      commanded = true;
    } else {
      plant.cycle();
    }
    log.push_back(recorder.record(core, truth, dt));
  }
  return 0;
}

bool in_window(const Cycle& c) { return !(c.t_s < 20.0 - 1e-9 || c.t_s >= 60.0 - 1e-9); }

// The figures over culmination ± 20 s.
struct WindowStats {
  double sum = 0, max = 0, max_t = 0, est_sum = 0, max_accel = 0;
  int n = 0, n_est = 0, accel_cycles = 0, rate_cycles = 0;
};

WindowStats window_stats(const std::vector<Cycle>& log) {
  WindowStats w;
  for (const Cycle& c : log) {
    if (!in_window(c)) continue;
    w.sum += c.err_deg * c.err_deg;
    if (c.err_deg > w.max) {
      w.max = c.err_deg;
      w.max_t = c.t_s;
    }
    if (std::isfinite(c.est_err_deg)) {
      w.est_sum += c.est_err_deg * c.est_err_deg;
      ++w.n_est;
    }
    w.accel_cycles += c.flags.accel_limited ? 1 : 0;
    for (std::size_t i = 0; i < 3; ++i)
      w.max_accel = std::max(w.max_accel, std::abs(c.target_a[i]));
    w.rate_cycles += c.flags.rate_limited ? 1 : 0;
    ++w.n;
  }
  return w;
}

void print_summary(ControlMode mode, const WindowStats& w, const std::vector<Cycle>& log,
                   double burst_deg) {
  const double rms = std::sqrt(w.sum / std::max(w.n, 1));
  fmt::print(
      "{} pass (in-process): error rms {:.5f} deg max {:.5f} deg at {:.2f} s; est rms "
      "{:.5f} deg; {} samples; accel-limited {} cycles, rate-limited {}; max target accel {:.1f} "
      "deg/s2\n",
      to_string(mode), rms, w.max, w.max_t, std::sqrt(w.est_sum / std::max(w.n_est, 1)), w.n,
      w.accel_cycles, w.rate_cycles, deg(w.max_accel));

  // Without the bursts: the RMS of the cycles below the threshold.
  double quiet_sum = 0;
  int quiet_n = 0;
  for (const Cycle& c : log) {
    if (!in_window(c) || c.err_deg >= burst_deg) continue;
    quiet_sum += c.err_deg * c.err_deg;
    ++quiet_n;
  }
  fmt::print("  below {:.3f} deg: rms {:.5f} deg over {} samples ({} above)\n", burst_deg,
             std::sqrt(quiet_sum / std::max(quiet_n, 1)), quiet_n, w.n - quiet_n);
}

// Share of the squared error per 0.5 s; sum is the window's total.
void print_energy(const std::vector<Cycle>& log, double sum) {
  fmt::print("\nsquared error per 0.5 s, share of the window's total (bins above 1%):\n");
  for (double from = 20.0; from < 60.0 - 1e-9; from += 0.5) {
    double e2 = 0;
    for (const Cycle& c : log) {
      if (c.t_s >= from - 1e-9 && c.t_s < from + 0.5 - 1e-9) e2 += c.err_deg * c.err_deg;
    }
    if (e2 > 0.01 * sum) fmt::print("  {:5.1f} s: {:5.1f}%\n", from, 100.0 * e2 / sum);
  }
}

// Bursts: runs of cycles above the threshold (gaps of up to 3 cycles joined).
void print_bursts(const std::vector<Cycle>& log, double burst_deg) {
  fmt::print("\nbursts above {:.3f} deg (t from power-on, culmination at 40 s):\n", burst_deg);
  for (std::size_t i = 0; i < log.size();) {
    if (log[i].err_deg < burst_deg || log[i].t_s < 20.0 || log[i].t_s >= 60.0) {
      ++i;
      continue;
    }
    std::size_t end = i, k = i;
    while (k < log.size() && k <= end + 3) {
      if (log[k].err_deg >= burst_deg) end = k;
      ++k;
    }
    double peak = 0, peak_t = 0, peak_est = 0;
    bool accel = false;
    for (std::size_t m = i; m <= end; ++m) {
      if (log[m].err_deg > peak) {
        peak = log[m].err_deg;
        peak_t = log[m].t_s;
        peak_est = log[m].est_err_deg;
      }
      accel = accel || log[m].flags.accel_limited;
    }
    fmt::print(
        "  {:.2f}..{:.2f} s: peak {:.4f} deg at {:.2f} s (est err {:.4f}), accel-limited {}\n",
        log[i].t_s, log[end].t_s, peak, peak_t, peak_est, accel ? "yes" : "no");
    i = end + 1;
  }
}

// Up to 40 times, then the count.
std::string time_list(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t k = 0; k < v.size() && k < 40; ++k) s += (k ? " " : "") + v[k];
  if (v.size() > 40) s += fmt::format(" ... ({} in all)", v.size());
  return s;
}

// Reversals: the targets' rate, the joints' true rate and the gear's flank (shaft torque).
void print_reversals(const std::vector<Cycle>& log) {
  fmt::print("\nreversals in 20..60 s (target rate / joint rate / shaft torque sign):\n");
  for (int j = 0; j < 3; ++j) {
    const auto i = static_cast<std::size_t>(j);
    int last_tv_sign = 0, last_jv_sign = 0, last_tq_sign = 0;
    std::vector<std::string> tv, jv, tq;
    for (const Cycle& c : log) {
      if (c.t_s < 20.0 || c.t_s >= 60.0) continue;
      const int a = sign(c.target_v[i], 1e-6), b = sign(c.joint_v[i], 1e-4),
                d = sign(c.shaft_torque[i], 1e-3);
      if (a != 0 && last_tv_sign != 0 && a != last_tv_sign)
        tv.push_back(fmt::format("{:.2f}", c.t_s));
      if (b != 0 && last_jv_sign != 0 && b != last_jv_sign)
        jv.push_back(fmt::format("{:.2f}", c.t_s));
      if (d != 0 && last_tq_sign != 0 && d != last_tq_sign)
        tq.push_back(fmt::format("{:.2f}", c.t_s));
      if (a != 0) last_tv_sign = a;
      if (b != 0) last_jv_sign = b;
      if (d != 0) last_tq_sign = d;
    }
    fmt::print(
        "  leg {}: target rate {} [{}]\n         joint rate  {} [{}]\n         flank       {} "
        "[{}]\n",
        j + 1, tv.size(), time_list(tv), jv.size(), time_list(jv), tq.size(), time_list(tq));
  }
}

// The joints' loads: where a leg's gravity torque is small, wind can move it in the backlash.
void print_loads(const std::vector<Cycle>& log) {
  fmt::print(
      "\nloads every 0.5 s (gravity / wind torque per joint, N m; twist = motor - joint, "
      "arcmin):\n");
  for (const Cycle& c : log) {
    const double k = c.t_s * 2.0;
    if (c.t_s < 20.0 || c.t_s >= 60.0 || std::abs(k - std::round(k)) > 1e-6) continue;
    fmt::print(
        "  {:6.2f} s: grav {:7.2f} {:7.2f} {:7.2f}  wind {:6.2f} {:6.2f} {:6.2f}  twist {:6.2f} "
        "{:6.2f} {:6.2f}\n",
        c.t_s, c.gravity[0], c.gravity[1], c.gravity[2], c.wind[0], c.wind[1], c.wind[2],
        deg(c.twist[0]) * 60, deg(c.twist[1]) * 60, deg(c.twist[2]) * 60);
  }
}

void print_trace(const std::vector<Cycle>& log, double trace_from, double trace_to) {
  fmt::print(
      "\n   t s    err°    est°  flags | target v °/s (1 2 3) | target a °/s² (1 2 3) | joint v "
      "°/s "
      "(1 2 3) | shaft Nm (1 2 3) | β err ° (1 2 3) | corr ° | e ° | twist ' true / measured (1 "
      "2 3)\n");
  for (const Cycle& c : log) {
    if (c.t_s < trace_from || c.t_s > trace_to) continue;
    fmt::print(
        "{:7.2f} {:7.4f} {:7.4f} {:>5} | {:7.3f} {:7.3f} {:7.3f} | {:7.1f} {:7.1f} {:7.1f} | "
        "{:7.3f} {:7.3f} {:7.3f} | {:6.2f} {:6.2f} {:6.2f} | {:7.4f} {:7.4f} {:7.4f} | {:.4f} | "
        "{:.4f} | {:5.2f} {:5.2f} {:5.2f} / {:5.2f} {:5.2f} {:5.2f}\n",
        c.t_s, c.err_deg, c.est_err_deg, flag_text(c.flags), deg(c.target_v[0]), deg(c.target_v[1]),
        deg(c.target_v[2]), deg(c.target_a[0]), deg(c.target_a[1]), deg(c.target_a[2]),
        deg(c.joint_v[0]), deg(c.joint_v[1]), deg(c.joint_v[2]), c.shaft_torque[0],
        c.shaft_torque[1], c.shaft_torque[2], deg(c.beta_err[0]), deg(c.beta_err[1]),
        deg(c.beta_err[2]), deg(c.correction.norm()), deg(c.error.norm()), 60 * deg(c.twist[0]),
        60 * deg(c.twist[1]), 60 * deg(c.twist[2]), 60 * deg(c.measured_twist[0]),
        60 * deg(c.measured_twist[1]), 60 * deg(c.measured_twist[2]));
  }
}

}  // namespace

int main(int argc, char** argv) {
  const AcuConfig acu = tuned_config(argc, argv);
  if (const std::string e = validate(acu); !e.empty()) {
    fmt::print(stderr, "config: {}\n", e);
    return 2;
  }
  const double burst_deg = arg(argc, argv, "--burst-deg", 0.02);
  const double trace_from = arg(argc, argv, "--trace-from", -1.0);
  const double trace_to = arg(argc, argv, "--trace-to", -1.0);
  const plant::PlantSetup setup = plant_setup(argc, argv);

  AcuCore core(acu);
  InProcessPlant plant(setup, core);
  std::vector<Cycle> log;
  if (const int status = fly_pass(acu, core, plant, log); status != 0) return status;
  if (core.faults() != 0) fmt::print("FAULTS 0x{:x}\n", core.faults());

  const WindowStats w = window_stats(log);
  print_summary(acu.loop.initial_mode, w, log, burst_deg);
  if (flag(argc, argv, "--energy")) print_energy(log, w.sum);
  print_bursts(log, burst_deg);
  if (flag(argc, argv, "--reversals")) print_reversals(log);
  if (flag(argc, argv, "--loads")) print_loads(log);
  if (trace_from >= 0.0) print_trace(log, trace_from, trace_to);
  return 0;
}
