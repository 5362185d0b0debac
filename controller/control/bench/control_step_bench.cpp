// Cost of one control cycle and of accepting a program track. Run from a release build:
//   /tmp/build-control-rel/controller/control/zenith_controller_control_bench
#include <benchmark/benchmark.h>

#include <vector>

#include "controller/control/closed_loop.hpp"
#include "controller/control/overhead_pass.hpp"
#include "controller/kinematics/inverse_kinematics.hpp"

namespace zenith::ctl {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;

OverheadPass zenith_pass() {
  OverheadPass pass;
  pass.max_elevation_rad = 0.5 * kPi;
  pass.culmination_ns = 200 * kSecond;
  return pass;
}

// The pass from el 33° up through zenith and down again, ±100 s, `points` long.
ProgramTrackCommand pass_command(std::int64_t points = 201) {
  const OverheadPass pass = zenith_pass();
  const std::int64_t half_ns = 100 * kSecond;
  return pass_table(pass, pass.culmination_ns - half_ns, pass.culmination_ns + half_ns,
                    2 * half_ns / (points - 1));
}

// The inputs a real loop would see over a zenith pass, recorded from the simple model, so that
// the benchmark times step() alone on realistic, varying data.
struct Recording {
  ProgramTrackCommand table;
  std::vector<ControlInputs> inputs;
  ControlInputs start;
};

Recording record(ControlMode mode) {
  Recording r;
  r.table = pass_command();
  const ControlConfig config;
  SimpleMountModel model(SimpleMountModelParams{});
  ControlLaw law(config);
  const std::int64_t t0 = r.table.points.front().t_ns;
  JointAngles alpha{};
  solve_ik(config.geometry, config.workspace,
           pointing_from_boresight(mount_boresight_from_site({}, r.table.points.front().site)),
           alpha);
  model.reset(alpha, t0 - 2 * config.cycle_ns);
  model.sync(t0 - config.cycle_ns);
  MountReadings m = model.sync(t0);
  r.start = {m.sync_ns, m.beta, m.alpha_actual_rad, true};
  law.command(ModeCommand{mode}, AcuState::kOperational, t0);
  law.reset(r.start);
  law.command(r.table, AcuState::kOperational, t0);
  ControlOutputs out;
  for (std::int64_t t = t0 + config.cycle_ns; t < r.table.points.back().t_ns;
       t += config.cycle_ns) {
    m = model.sync(t);
    r.inputs.push_back({m.sync_ns, m.beta, m.alpha_actual_rad, true});
    law.step(r.inputs.back(), out);
    model.set_targets(out.target_rad);
  }
  return r;
}

void BM_Step(benchmark::State& state, ControlMode mode, bool calibrated) {
  const Recording r = record(mode);
  ControlConfig config;
  // A calibration of the nominal mount: the same inputs, each estimate (β and α) solved by
  // Newton from the last cycle's pose.
  if (calibrated) config.calibrated_geometry = nominal_full_geometry(config.geometry);
  ControlLaw law{config};
  law.command(ModeCommand{mode}, AcuState::kOperational, r.start.sync_ns);
  law.reset(r.start);
  law.command(r.table, AcuState::kOperational, r.start.sync_ns);
  ControlOutputs out;
  std::size_t i = 0;
  for (auto _ : state) {
    law.step(r.inputs[i], out);
    benchmark::DoNotOptimize(out);
    if (++i == r.inputs.size()) i = 0;  // time jumps back: the law copes (bounded dt)
  }
  state.counters["cycles_recorded"] = static_cast<double>(r.inputs.size());
}
BENCHMARK_CAPTURE(BM_Step, workspace, ControlMode::kWorkspace, false);
BENCHMARK_CAPTURE(BM_Step, joint, ControlMode::kJoint, false);
BENCHMARK_CAPTURE(BM_Step, workspace_calibrated, ControlMode::kWorkspace, true);

// The control law and the simple model together: what a closed-loop test costs per cycle.
void BM_ClosedLoopCycle(benchmark::State& state) {
  const ProgramTrackCommand table = pass_command();
  ClosedLoop loop(ControlConfig{}, SimpleMountModelParams{},
                  mount_boresight_from_site({}, table.points.front().site),
                  table.points.front().t_ns);
  if (!loop.command(table).accepted) state.SkipWithError("track refused");
  // 20 000 cycles cover the pass; past its end the loop holds, which costs about the same.
  for (auto _ : state) benchmark::DoNotOptimize(loop.cycle());
}
BENCHMARK(BM_ClosedLoopCycle);

// Accepting a program track: validation (IK with margins at every point and along the spline)
// plus building the spline. Not in the 10 ms loop.
void BM_AcceptProgramTrack(benchmark::State& state) {
  const ProgramTrackCommand table = pass_command(state.range(0));
  const ControlConfig config;
  for (auto _ : state) {
    ControlLaw law(config);
    law.reset(ControlInputs{});  // holds zenith
    const ValidationResult r =
        law.command(table, AcuState::kOperational, table.points.front().t_ns);
    if (!r.accepted) state.SkipWithError(r.reason.c_str());
    benchmark::DoNotOptimize(r);
  }
  state.SetLabel(std::to_string(table.points.size()) + " points");
}
BENCHMARK(BM_AcceptProgramTrack)->Arg(201)->Arg(2001)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace zenith::ctl

BENCHMARK_MAIN();
