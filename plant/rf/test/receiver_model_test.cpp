// The receiver's detector: its noise against (10/ln 10) √(2 / (C/N0 T)), its latency, the window
// and level_valid, lock and reacquisition with hysteresis, scintillation's σ and correlation,
// determinism and no allocation.
#include "plant/rf/receiver_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "plant/rf/test/receiver_rig.hpp"
#include "tools/testing/allocation_counter.hpp"

namespace zenith::plant::rf {
namespace {

using testing::kStepNs;
using testing::ReceiverRig;
using testing::still_config;

constexpr std::int64_t kMs = 1'000'000;

struct Stats {
  double mean = 0.0;
  double sigma = 0.0;
};
Stats stats_of(const std::vector<double>& v) {
  Stats s;
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  for (double x : v) s.sigma += (x - s.mean) * (x - s.mean);
  s.sigma = std::sqrt(s.sigma / static_cast<double>(v.size() - 1));
  return s;
}

TEST(ReceiverModel, LevelNoiseIsTheDetectorsFormula) {
  for (const double cn0 : {50.0, 60.0}) {
    for (const std::int64_t t_ms : {20, 100}) {
      RfConfig c = still_config();
      c.receiver.cn0_dbhz = cn0;
      c.receiver.averaging_time_ms = t_ms;
      ReceiverRig rig(c, 11);
      // Windows that do not overlap: independent readings.
      std::vector<double> levels;
      for (int k = 1; k <= 4000; ++k) {
        const std::int64_t t = k * t_ms * kMs + c.receiver.latency_ms * kMs;
        rig.run_to(t);
        const canopen::ReceiverReading r = rig.model.reading_at(t);
        ASSERT_TRUE(r.level_valid);
        levels.push_back(r.level_dbm);
      }
      const Stats s = stats_of(levels);
      const double expected = ReceiverModel::level_sigma_db(cn0, static_cast<double>(t_ms) * 1e-3);
      // 4000 samples: the measured σ within 1/√(2 × 4000) = 1.1 % (1σ) of the true one.
      EXPECT_NEAR(s.sigma / expected, 1.0, 0.04) << cn0 << " dB-Hz, " << t_ms << " ms";
      EXPECT_NEAR(s.mean, c.receiver.beacon_level_dbm, 4 * expected / std::sqrt(4000.0));
    }
  }
  // The formula itself: 60 dB-Hz over 100 ms is 0.0194 dB.
  EXPECT_NEAR(ReceiverModel::level_sigma_db(60.0, 0.1), 10 / std::log(10.0) * std::sqrt(2e-5),
              1e-15);
}

TEST(ReceiverModel, AStepOffAxisShowsExactlyTheLatencyLater) {
  RfConfig c = still_config();
  c.receiver.cn0_dbhz = 120.0;  // σ 2e-5 dB: the step stands out
  c.receiver.latency_ms = 7;
  c.receiver.averaging_time_ms = 50;
  ReceiverRig rig(c);
  const double off = rig.model.antenna().half_power_beamwidth_rad() / 2;  // −3.01 dB
  const std::int64_t t0 = 1000 * kMs;
  rig.run_to(t0 - kStepNs);
  rig.run_to(t0 + 200 * kMs, off);
  const double ref = c.receiver.beacon_level_dbm;
  const double latency = 7 * kMs;
  // The window ending before t0 has not seen it; the one ending at t0 has one step of it; the
  // one a window later is all of it.
  EXPECT_NEAR(rig.model.reading_at(t0 + latency - kStepNs).level_dbm, ref, 1e-3);
  const double a = std::pow(10.0, rig.model.antenna().gain_db(off) / 20);
  EXPECT_NEAR(rig.model.reading_at(t0 + latency).level_dbm,
              ref + 20 * std::log10((49.0 + a) / 50.0), 1e-3);
  EXPECT_LT(rig.model.reading_at(t0 + latency).level_dbm, ref - 0.01);
  EXPECT_NEAR(rig.model.reading_at(t0 + latency + 49 * kMs).level_dbm, ref - 10 * std::log10(2.0),
              1e-3);
  EXPECT_NEAR(rig.model.reading_at(t0 + latency + 48 * kMs).level_dbm,
              ref + 20 * std::log10((1.0 + 49.0 * a) / 50.0), 1e-3);
  // The truth has it at once.
  EXPECT_NEAR(rig.model.truth().off_axis_rad, off, 1e-12);
  EXPECT_NEAR(rig.model.truth().gain_db, -10 * std::log10(2.0), 1e-6);
}

TEST(ReceiverModel, AScanAcrossTheBeamShowsTheNullAndTheSidelobe) {
  // What makes a false peak possible: off axis by the first sidelobe's angle the receiver sees
  // a local maximum, 22.9 dB down, past a null where it loses the carrier.
  RfConfig c = still_config();
  c.receiver.cn0_dbhz = 100.0;  // 77 dB-Hz on the sidelobe: σ 0.003 dB
  c.receiver.lock_threshold_dbhz = 30.0;
  ReceiverRig rig(c);
  const AntennaPattern& a = rig.model.antenna();
  const auto level_at = [&](double off_axis_rad) {
    rig.run_to(rig.t_next_ns + 200 * kMs, off_axis_rad);
    return rig.model.reading_at(rig.t_next_ns - kStepNs);
  };
  const canopen::ReceiverReading on_lobe = level_at(a.first_sidelobe_rad());
  EXPECT_TRUE(on_lobe.level_valid);
  EXPECT_NEAR(on_lobe.level_dbm, c.receiver.beacon_level_dbm + a.first_sidelobe_db(), 0.01);
  EXPECT_LT(level_at(a.first_sidelobe_rad() * 0.97).level_dbm, on_lobe.level_dbm);
  EXPECT_LT(level_at(a.first_sidelobe_rad() * 1.03).level_dbm, on_lobe.level_dbm);
  EXPECT_FALSE(level_at(a.first_null_rad()).locked);  // 100 − 100 dB: nothing there
}

TEST(ReceiverModel, LocksAfterReacquisitionAndValidAfterAWholeWindow) {
  RfConfig c = still_config();
  c.receiver.cn0_dbhz = 50.0;
  c.receiver.lock_threshold_dbhz = 40.0;
  c.receiver.lock_hysteresis_db = 3.0;
  c.receiver.reacquisition_ms = 500;
  c.receiver.averaging_time_ms = 100;
  c.receiver.latency_ms = 0;
  ReceiverRig rig(c);
  EXPECT_FALSE(rig.model.reading_at(0).locked);  // before the first update: the default
  rig.run_to(499 * kMs);
  EXPECT_FALSE(rig.model.truth().locked);
  rig.run_to(500 * kMs);  // above threshold + hysteresis since t = 0, for 500 ms
  EXPECT_TRUE(rig.model.truth().locked);
  canopen::ReceiverReading r = rig.model.reading_at(500 * kMs);
  EXPECT_TRUE(r.locked);
  EXPECT_FALSE(r.level_valid);
  rig.run_to(700 * kMs);
  EXPECT_FALSE(rig.model.reading_at(598 * kMs).level_valid);  // (498, 598] holds unlocked steps
  EXPECT_TRUE(rig.model.reading_at(599 * kMs).level_valid);   // (499, 599]: all locked
  // Unlocked the level is the noise in the detector's band and the C/N0 is not there.
  r = rig.model.reading_at(400 * kMs);
  EXPECT_FALSE(r.locked);
  EXPECT_EQ(r.cn0_dbhz, 0.0);
  EXPECT_NEAR(r.level_dbm, -70.0 - 50.0 + 40.0, 1e-9);  // N0 B: −120 dBm/Hz over 10 kHz
  r = rig.model.reading_at(700 * kMs);
  EXPECT_NEAR(r.cn0_dbhz, 50.0, 1e-9);
}

TEST(ReceiverModel, LockThresholdAndAveragingTimeAreSettable) {
  RfConfig c = still_config();
  c.receiver.cn0_dbhz = 50.0;
  ReceiverRig rig(c);
  rig.run_to(100 * kMs);
  EXPECT_TRUE(rig.model.truth().locked);
  rig.model.set_lock_threshold_dbhz(55.0);
  rig.run_to(101 * kMs);
  EXPECT_FALSE(rig.model.truth().locked);
  EXPECT_EQ(rig.model.lock_threshold_dbhz(), 55.0);
  rig.model.set_averaging_time_ms(5000);
  EXPECT_EQ(rig.model.averaging_time_ms(), kMaxAveragingTimeMs);
  rig.model.set_averaging_time_ms(0);
  EXPECT_EQ(rig.model.averaging_time_ms(), 1);
}

TEST(ReceiverModel, TheHistoryHoldsTheLongestWindowAfterTheLongestLatency) {
  RfConfig c = still_config();
  c.receiver.averaging_time_ms = kMaxAveragingTimeMs;
  c.receiver.latency_ms = kMaxLatencyMs;
  ReceiverRig rig(c);
  rig.run_to(10'000 * kMs);
  const canopen::ReceiverReading r = rig.model.reading_at(10'000 * kMs);
  EXPECT_TRUE(r.level_valid);
  EXPECT_NEAR(r.level_dbm, c.receiver.beacon_level_dbm, 0.01);
  // A history too short for the window (the first second) is not valid.
  ReceiverRig young(c);
  young.run_to(1200 * kMs);
  EXPECT_TRUE(young.model.reading_at(1200 * kMs).locked);
  EXPECT_FALSE(young.model.reading_at(1200 * kMs).level_valid);
}

TEST(ReceiverModel, ScintillationHasItsSigmaAndCorner) {
  Scintillation s(0.3, 0.5, 99);
  const double dt = 1e-3;
  const int n = 2'000'000;  // 2000 s, about 3000 correlation times
  const int lag = 200;      // 0.2 s: ρ = exp(−2π 0.5 0.2) = 0.533
  std::vector<double> x(n);
  for (int k = 0; k < n; ++k) x[k] = s.step(dt);
  const Stats st = stats_of(x);
  EXPECT_NEAR(st.sigma, 0.3, 0.3 * 0.05);
  double c = 0.0;
  for (int k = 0; k + lag < n; ++k) c += (x[k] - st.mean) * (x[k + lag] - st.mean);
  c /= (n - lag) * st.sigma * st.sigma;
  EXPECT_NEAR(c, std::exp(-2 * std::numbers::pi * 0.5 * 0.2), 0.03);
  // In the receiver it moves level and C/N0 together, and the truth shows it.
  RfConfig cfg = still_config();
  cfg.receiver.scintillation_sigma_db = 0.3;
  ReceiverRig rig(cfg);
  rig.run_to(3000 * kMs);
  const RfTruth& t = rig.model.truth();
  EXPECT_NE(t.scintillation_db, 0.0);
  EXPECT_NEAR(t.level_dbm, cfg.receiver.beacon_level_dbm + t.scintillation_db, 1e-9);
  EXPECT_NEAR(t.cn0_dbhz, cfg.receiver.cn0_dbhz + t.scintillation_db, 1e-9);
}

TEST(ReceiverModel, SameSeedSameReadingsAndNoAllocation) {
  RfConfig c = still_config();
  c.receiver.scintillation_sigma_db = 0.2;
  ReceiverRig a(c, 5), b(c, 5), other(c, 6);
  const long before = zenith::testing::allocation_count();
  double diff_same = 0.0, diff_other = 0.0;
  for (int k = 1; k <= 300; ++k) {
    const std::int64_t t = k * 10 * kMs;
    a.run_to(t, 0.002);
    b.run_to(t, 0.002);
    other.run_to(t, 0.002);
    const double la = a.model.reading_at(t).level_dbm;
    diff_same = std::max(diff_same, std::abs(la - b.model.reading_at(t).level_dbm));
    diff_other = std::max(diff_other, std::abs(la - other.model.reading_at(t).level_dbm));
  }
  EXPECT_EQ(zenith::testing::allocation_count(), before);
  EXPECT_EQ(diff_same, 0.0);
  EXPECT_GT(diff_other, 0.0);
}

}  // namespace
}  // namespace zenith::plant::rf
