// Benchmarks of the plant's forward solver: the 1 kHz warm-started solve along a moving
// trajectory (the plant's per-tick cost), a cold solve with continuation from home, and a large
// jump between calls.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "plant/kinematics/boresight.hpp"
#include "plant/kinematics/forward_solver.hpp"

namespace {

using zenith::plant::ForwardSolver;
using zenith::plant::GeometryErrors;
using zenith::plant::JointAngles;
using zenith::plant::MechanismGeometry;

constexpr double kDeg = std::numbers::pi / 180.0;

MechanismGeometry erroneous_geometry() {
  GeometryErrors e;
  e.legs[0].lower_link_error_m = 2e-6;
  e.legs[1].upper_hinge_offset_m = {1e-6, -2e-6, 1e-6};
  e.legs[2].lower_axis_tilt_rad = {1e-4, -2e-4};
  return MechanismGeometry::with_errors(e);
}

// alpha at tick k of a 1 kHz trajectory: each leg +-0.8 deg around home at 0.3 Hz.
JointAngles trajectory(double home_rad, long tick) {
  const double t_s = static_cast<double>(tick) * 1e-3;
  JointAngles a{};
  for (std::size_t i = 0; i < a.size(); ++i) {
    a[i] = home_rad +
           0.8 * kDeg * std::sin(2 * std::numbers::pi * 0.3 * t_s + 2.1 * static_cast<double>(i));
  }
  return a;
}

void BM_WarmSolveTrajectory1kHz(benchmark::State& state) {
  ForwardSolver solver(erroneous_geometry());
  const double home = solver.home_joint_angle_rad();
  long tick = 0;
  long failures = 0;
  long iterations = 0;
  solver.solve(trajectory(home, tick));
  for (auto _ : state) {
    const auto r = solver.solve(trajectory(home, ++tick));
    failures += r.status != zenith::plant::SolveStatus::ok;
    iterations += r.iterations;
    benchmark::DoNotOptimize(r);
  }
  state.counters["failures"] = static_cast<double>(failures);
  state.counters["newton_it"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_WarmSolveTrajectory1kHz);

void BM_WarmSolveAndBoresight(benchmark::State& state) {
  const MechanismGeometry g = erroneous_geometry();
  ForwardSolver solver(g);
  const double home = solver.home_joint_angle_rad();
  long tick = 0;
  for (auto _ : state) {
    const auto r = solver.solve(trajectory(home, ++tick));
    benchmark::DoNotOptimize(zenith::plant::true_boresight(g, r.pose));
  }
}
BENCHMARK(BM_WarmSolveAndBoresight);

// Cold start (reset, converge at home, walk to the target): target 3 deg per leg from home.
void BM_ColdSolve(benchmark::State& state) {
  ForwardSolver solver(erroneous_geometry());
  const double home = solver.home_joint_angle_rad();
  const JointAngles target{home + 3.0 * kDeg, home - 2.0 * kDeg, home + 1.0 * kDeg};
  long steps = 0;
  for (auto _ : state) {
    solver.reset();
    const auto r = solver.solve(target);
    steps += r.continuation_steps;
    benchmark::DoNotOptimize(r);
  }
  state.counters["steps"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_ColdSolve);

// The project's first, flat design (R 0.1, L 0.08, H 0.024 m), whose mirror branch has a
// forward-singular ring around zenith (forward_solver.hpp).
ForwardSolver flat_solver(const GeometryErrors& errors = {}) {
  zenith::plant::ForwardSolverConfig config;
  config.platform_separation_m = 0.024;
  return ForwardSolver(MechanismGeometry::with_errors(errors, 0.100, 0.080), config);
}

// Cold start to a target past the flat design's singular ring (the walk crosses it).
void BM_ColdSolveAcrossSingularRing(benchmark::State& state) {
  ForwardSolver solver = flat_solver();
  const double home = solver.home_joint_angle_rad();
  const JointAngles target{home + 6.0 * kDeg, home - 3.0 * kDeg, home - 3.0 * kDeg};
  long steps = 0;
  for (auto _ : state) {
    solver.reset();
    const auto r = solver.solve(target);
    steps += r.continuation_steps + r.rejected_steps;
    benchmark::DoNotOptimize(r);
  }
  state.counters["attempts"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_ColdSolveAcrossSingularRing);

// The failure path: alpha pushed past the fold of an erroneous flat mechanism (one lower link
// 0.1 mm long), from a good solution just before it. Every call walks up to the fold, gives up.
void BM_FailingSolvePastFold(benchmark::State& state) {
  GeometryErrors e;
  e.legs[0].lower_link_error_m = 1e-4;
  ForwardSolver solver = flat_solver(e);
  const double home = solver.home_joint_angle_rad();
  // Along the leg-1 tilt direction: lift legs 2 and 3, lower leg 1.
  JointAngles alpha{home, home, home};
  zenith::plant::ForwardResult r = solver.solve(alpha);
  while (r.status == zenith::plant::SolveStatus::ok) {
    alpha = {alpha[0] - 0.001 * kDeg, alpha[1] + 0.001 * kDeg, alpha[2] + 0.001 * kDeg};
    r = solver.solve(alpha);
  }
  const JointAngles past{alpha[0] - 0.5 * kDeg, alpha[1] + 0.5 * kDeg, alpha[2] + 0.5 * kDeg};
  long ok = 0;
  for (auto _ : state) {
    const auto f = solver.solve(past);
    ok += f.status == zenith::plant::SolveStatus::ok;
    benchmark::DoNotOptimize(f);
  }
  state.counters["ok"] = static_cast<double>(ok);
}
BENCHMARK(BM_FailingSolvePastFold);

}  // namespace

BENCHMARK_MAIN();
