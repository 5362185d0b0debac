// Cost of CycleTiming::add() (once per 10 ms cycle) and of summary(). Run from a release build:
//   /tmp/build-rt-rel/controller/realtime/zenith_controller_realtime_bench
#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

#include "controller/realtime/cycle_timing.hpp"

namespace zenith::ctl {
namespace {

constexpr std::int64_t kCycleNs = 10'000'000;

// A loop's worth of varied samples (latency 5..200 µs, compute 0.2..12 ms, some overruns), so
// that add() walks different buckets instead of one hot cache line.
std::vector<CycleSample> samples(std::size_t n) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::int64_t> latency_ns(5'000, 200'000);
  std::uniform_int_distribution<std::int64_t> compute_ns(200'000, 12'000'000);
  std::vector<CycleSample> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    CycleSample& s = out[k];
    s.deadline_ns = static_cast<std::int64_t>(k + 1) * kCycleNs;
    s.woke_ns = s.deadline_ns + latency_ns(rng);
    s.compute_start_ns = s.woke_ns + 500;
    s.compute_end_ns = s.compute_start_ns + compute_ns(rng);
  }
  return out;
}

void BM_Add(benchmark::State& state) {
  const std::vector<CycleSample> in = samples(4096);
  auto timing = std::make_unique<CycleTiming>(kCycleNs);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(timing->add(in[k]));
    k = (k + 1) & (in.size() - 1);
  }
}
BENCHMARK(BM_Add);

void BM_Summary(benchmark::State& state) {
  const std::vector<CycleSample> in = samples(4096);
  auto timing = std::make_unique<CycleTiming>(kCycleNs);
  for (const CycleSample& s : in) timing->add(s);
  for (auto _ : state) benchmark::DoNotOptimize(timing->summary());
}
BENCHMARK(BM_Summary)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace zenith::ctl

BENCHMARK_MAIN();
