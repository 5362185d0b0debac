// The beacon metrics of bench/run/tracking_metrics.hpp on synthetic truth whose answers are known:
// a boresight circling a point off the beacon.
#include "bench/run/tracking_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace zenith::bench {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kS = 1'000'000'000;
constexpr double kDeg = M_PI / 180.0;

Eigen::Vector3d tilted(double x_deg, double y_deg) {
  return Eigen::Vector3d(std::tan(x_deg * kDeg), std::tan(y_deg * kDeg), 1.0).normalized();
}

// 100 s at 100 Hz: the beacon at the zenith, the boresight circling (radius 0.2°, period 2 s) a
// centre `centre_deg(t)` off it along x; the gain of a 1.4° beam on the true off-axis angle.
template <class Centre>
Collected circling(Centre centre_deg) {
  Collected d;
  for (int i = 0; i < 10'000; ++i) {
    const std::int64_t t = i * 10 * kMs;
    const double phase = 2.0 * M_PI * static_cast<double>(t) / (2.0 * kS);
    const Eigen::Vector3d b = tilted(centre_deg(t) + 0.2 * std::cos(phase), 0.2 * std::sin(phase));
    zenith_plant_PlantTruth tr{};
    tr.t_ns = t;
    for (int k = 0; k < 3; ++k) tr.boresight_site[k] = b[k];
    tr.receiver.present = true;
    tr.receiver.beacon_site[2] = 1.0;
    const double off_deg = std::acos(std::clamp(b.z(), -1.0, 1.0)) / kDeg;
    tr.receiver.gain_db = -12.0 * (off_deg / 1.4) * (off_deg / 1.4);
    d.truth.push_back(tr);
  }
  return d;
}

std::map<std::string, double> beacon(const Collected& d, const TrackingFacts& f, std::int64_t from,
                                     std::int64_t to) {
  std::map<std::string, double> m;
  beacon_metrics(d, f, from, to, m);
  return m;
}

TEST(TrackingMetrics, TheScanCentreAndTheLossOfACircleOffTheBeacon) {
  const Collected d = circling([](std::int64_t) { return 0.03; });
  TrackingFacts f;
  f.centre_period_ns = 2 * kS;
  const auto m = beacon(d, f, 10 * kS, 90 * kS);
  // The period's window holds both its ends, 201 samples: one of the circle's counts twice, up to
  // 0.2° / 201 = 0.001° towards it.
  EXPECT_NEAR(m.at("beacon_centre_error_rms_deg"), 0.03, 1.1e-3);
  EXPECT_NEAR(m.at("beacon_centre_error_max_deg"), 0.03, 1.1e-3);
  // The mean loss of a circle of radius a about a centre e off: 12 (a² + e²) / θ3dB².
  EXPECT_NEAR(m.at("beacon_loss_mean_db"), 12.0 * (0.04 + 0.0009) / (1.4 * 1.4), 1e-3);
  EXPECT_GT(m.at("beacon_loss_p99_db"), m.at("beacon_loss_mean_db"));
  // Judged on the boresight itself, the circle's radius shows.
  f.centre_period_ns = 0;
  EXPECT_GT(beacon(d, f, 10 * kS, 90 * kS).at("beacon_centre_error_rms_deg"), 0.15);
  // Neither time applies without its start.
  EXPECT_FALSE(m.contains("acquisition_s"));
  EXPECT_FALSE(m.contains("recovery_s"));
}

TEST(TrackingMetrics, AcquiredOnceTheNextTenSecondsAreWithinTheFigure) {
  // 0.1° off until 30 s, then 0.01°: acquired at 30 s, 25 s after the scan began at 5 s.
  const Collected d = circling([](std::int64_t t) { return t < 30 * kS ? 0.1 : 0.01; });
  TrackingFacts f;
  f.centre_period_ns = 2 * kS;
  f.acquire_from_ns = 5 * kS;
  f.signal_back_ns = 40 * kS;
  const auto m = beacon(d, f, 0, 100 * kS);
  // The centred 2 s mean straddles the change for a second either side of it.
  EXPECT_NEAR(m.at("acquisition_s"), 25.0, 1.01);
  EXPECT_NEAR(m.at("recovery_s"), 0.0, 1e-9);
  // Never within it: NaN.
  const Collected far = circling([](std::int64_t) { return 0.05; });
  EXPECT_TRUE(std::isnan(beacon(far, f, 0, 100 * kS).at("acquisition_s")));
}

TEST(TrackingMetrics, NothingWithoutTheReceiversTruth) {
  Collected d = circling([](std::int64_t) { return 0.0; });
  for (auto& t : d.truth) t.receiver.present = false;
  EXPECT_TRUE(beacon(d, TrackingFacts{}, 0, 100 * kS).empty());
}

}  // namespace
}  // namespace zenith::bench
