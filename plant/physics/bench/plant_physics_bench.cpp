// Benchmarks of the plant's physics in the configuration the emulator runs: one 1 ms step, one
// 10 ms SYNC cycle (10 steps + the three drives' targets + the three encoder transmissions), the
// same with a full forward solve every step, and the parts (one drive step, encoder, wind, truth).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "plant/physics/plant_model.hpp"

namespace {

using zenith::plant::DriveDemand;
using zenith::plant::PlantModel;
using zenith::plant::PlantParams;

constexpr std::int64_t kSyncNs = 10'000'000;

// A tracking pass: every leg +-0.1 rad around home at 0.05 Hz (joint speeds up to 0.03 rad/s,
// a fast satellite pass), new targets every SYNC.
class Tracking {
 public:
  explicit Tracking(PlantModel& plant)
      : plant_(plant), home_rad_(plant.physics().truth().alpha_rad[0]) {}
  void sync() {
    auto& physics = plant_.physics();
    const std::int64_t t = physics.time_ns();
    const double t_s = static_cast<double>(t) * 1e-9;
    ++count_;
    for (int i = 0; i < 3; ++i) {
      const double target = home_rad_ + 0.1 * std::sin(2.0 * 3.14159265 * 0.05 * t_s + 2.1 * i);
      physics.set_demand(i, DriveDemand{true, false, target, t, count_});
    }
  }

 private:
  PlantModel& plant_;
  double home_rad_;
  std::uint32_t count_ = 0;
};

PlantParams params(const std::string& name, int kinematics_every_steps) {
  PlantParams p = zenith::plant::profile(name);
  p.physics.kinematics_every_steps = kinematics_every_steps;
  return p;
}

// One 1 ms physics step (targets every 10th step).
void BM_PlantStep(benchmark::State& state) {
  PlantModel plant(params("typical", static_cast<int>(state.range(0))));
  Tracking tracking(plant);
  long steps = 0;
  for (auto _ : state) {
    if (steps++ % 10 == 0) tracking.sync();
    plant.physics().step();
  }
  state.counters["solves_per_step"] = benchmark::Counter(
      static_cast<double>(plant.physics().full_solves()) / static_cast<double>(steps));
}
BENCHMARK(BM_PlantStep)->Arg(10)->Arg(1)->ArgName("kinematics_every_steps");

// One 10 ms SYNC cycle: targets, 10 steps, three encoder transmissions, three drive feedbacks.
void BM_PlantCycle10Steps(benchmark::State& state) {
  PlantModel plant(params("typical", static_cast<int>(state.range(0))));
  Tracking tracking(plant);
  std::uint32_t sum = 0;
  long cycles = 0;
  for (auto _ : state) {
    tracking.sync();
    auto& physics = plant.physics();
    physics.advance_to(physics.time_ns() + kSyncNs);
    for (int i = 0; i < 3; ++i) {
      sum += plant.encoder(i).position_counts(physics.time_ns());
      benchmark::DoNotOptimize(physics.feedback(i));
    }
    ++cycles;
  }
  benchmark::DoNotOptimize(sum);
  state.counters["solves_per_cycle"] = benchmark::Counter(
      static_cast<double>(plant.physics().full_solves()) / static_cast<double>(cycles));
  state.counters["x_real_time"] =
      benchmark::Counter(static_cast<double>(cycles) * 1e-2, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PlantCycle10Steps)->Arg(10)->Arg(1)->ArgName("kinematics_every_steps");

// The same cycle with the ideal profile (rigid gears, no wind, no noise).
void BM_PlantCycle10StepsIdeal(benchmark::State& state) {
  PlantModel plant(params("ideal", 10));
  Tracking tracking(plant);
  for (auto _ : state) {
    tracking.sync();
    plant.physics().advance_to(plant.physics().time_ns() + kSyncNs);
  }
}
BENCHMARK(BM_PlantCycle10StepsIdeal);

// The truth (pose refined by a Newton step, boresight), as published.
void BM_Truth(benchmark::State& state) {
  PlantModel plant(params("typical", 10));
  Tracking tracking(plant);
  tracking.sync();
  plant.physics().advance_to(5'000'000);
  for (auto _ : state) benchmark::DoNotOptimize(plant.physics().truth());
}
BENCHMARK(BM_Truth);

void BM_EncoderTransmission(benchmark::State& state) {
  PlantModel plant(params("typical", 10));
  plant.physics().advance_to(20'000'000);
  std::int64_t t = 10'000'000;
  for (auto _ : state) {
    benchmark::DoNotOptimize(plant.encoder(0).position_counts(t));
    t += 1000;
    if (t > 20'000'000) t = 10'000'000;
  }
}
BENCHMARK(BM_EncoderTransmission);

}  // namespace

BENCHMARK_MAIN();
