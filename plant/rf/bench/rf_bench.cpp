// What the RF model costs where the plant calls it: the pattern's gain (per physics step and per
// TPDO) against the Bessel functions it is tabulated from, a beacon's direction, one receiver
// update (per 1 ms physics step) and one reading (per TPDO, a 100 ms window of 1 ms steps).
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cstdint>

#include "plant/rf/antenna_pattern.hpp"
#include "plant/rf/receiver_model.hpp"

namespace {

using namespace zenith::plant::rf;

// Off-axis angles over the main lobe and the first sidelobes, a new one per call.
double next_angle(double& theta) {
  theta += 1.37e-4;
  if (theta > 0.06) theta -= 0.06;
  return theta;
}

void BM_GainDb(benchmark::State& state) {
  const AntennaPattern pattern{AntennaParams{}};
  double theta = 0.0;
  for (auto _ : state) benchmark::DoNotOptimize(pattern.gain_db(next_angle(theta)));
}
BENCHMARK(BM_GainDb);

void BM_GainDbFromBessel(benchmark::State& state) {
  const AntennaPattern pattern{AntennaParams{}};
  double theta = 0.0;
  for (auto _ : state) {
    const double u = pattern.u_per_sin() * std::sin(next_angle(theta));
    benchmark::DoNotOptimize(20.0 * std::log10(std::abs(pattern_field(u, pattern.pedestal()))));
  }
}
BENCHMARK(BM_GainDbFromBessel);

void BM_GeoBeaconDirection(benchmark::State& state) {
  const GeoBeacon geo{GeoBeaconParams{}};
  std::int64_t t = 0;
  for (auto _ : state) benchmark::DoNotOptimize(geo.direction_site(t += 1'000'000));
}
BENCHMARK(BM_GeoBeaconDirection);

void BM_ReceiverUpdate(benchmark::State& state) {
  ReceiverModel model(RfConfig{}, 1, 1'000'000);
  const Eigen::Vector3d boresight = model.beacon().direction_site(0);
  std::int64_t t = 0;
  for (auto _ : state) model.update(t += 1'000'000, boresight);
}
BENCHMARK(BM_ReceiverUpdate);

void BM_ReceiverReading(benchmark::State& state) {
  ReceiverModel model(RfConfig{}, 1, 1'000'000);
  const Eigen::Vector3d boresight = model.beacon().direction_site(0);
  std::int64_t t = 0;
  for (int k = 0; k < 2000; ++k) model.update(t += 1'000'000, boresight);
  for (auto _ : state) benchmark::DoNotOptimize(model.reading_at(t));
}
BENCHMARK(BM_ReceiverReading);

}  // namespace

BENCHMARK_MAIN();
