// Cost of one tracker cycle in each mode, on inputs recorded from the closed loop (so that the
// scans and the step track run their real branches). Run from a release build:
//   build/release/controller/tracking/zenith_controller_tracking_bench
#include <benchmark/benchmark.h>

#include <vector>

#include "controller/tracking/test/scenarios.hpp"

namespace zenith::ctl::tracking {
namespace {

std::vector<TrackerInputs> record(TrackingMode mode) {
  LoopParams p;
  p.tracking.mode = mode;
  TrackingLoop loop(p, test::pass_reference, test::pass_beacon(deg_to_rad(0.3)));
  std::vector<TrackerInputs> inputs;
  loop.run_until(60 * kSecondNs, [&](const TrackingLoop& l) { inputs.push_back(l.inputs()); });
  return inputs;
}

void BM_TrackerStep(benchmark::State& state) {
  const auto mode = static_cast<TrackingMode>(state.range(0));
  const std::vector<TrackerInputs> inputs = record(mode);
  TrackingConfig config;
  config.mode = mode;
  Tracker tracker(config);
  tracker.reset(inputs.front().sync_ns - kCycleNs);
  TrackerOutputs out;
  std::size_t i = 0;
  std::int64_t shift_ns = 0;
  for (auto _ : state) {
    TrackerInputs in = inputs[i];
    in.sync_ns += shift_ns;
    in.receiver.received_ns += shift_ns;
    tracker.step(in, out);
    benchmark::DoNotOptimize(out);
    if (++i == inputs.size()) {  // replay, later in time
      i = 0;
      shift_ns += 60 * kSecondNs;
    }
  }
  state.SetLabel(std::string(to_string(mode)));
}
BENCHMARK(BM_TrackerStep)->DenseRange(0, 3);

}  // namespace
}  // namespace zenith::ctl::tracking

BENCHMARK_MAIN();
