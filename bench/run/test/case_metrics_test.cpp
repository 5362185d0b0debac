// The metrics of bench/run/case_metrics.hpp on synthetic runs whose answers are known.
#include "bench/run/case_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace zenith::bench {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr double kDegToRad = M_PI / 180.0;

PlantFacts facts() {
  PlantFacts f;
  f.min_joint_rad = {0.1, 0.1, 0.1};
  f.max_joint_rad = {1.0, 1.0, 1.0};
  return f;
}

// Telemetry pointing at the zenith; the truth `error_deg` away from it, every 10 ms.
Collected run(int cycles, double error_deg, std::int64_t truth_offset_ns = 0) {
  Collected d;
  for (int i = 0; i < cycles; ++i) {
    const std::int64_t t = i * 10 * kMs;
    zenith_acu_AcuTelemetry tel{};
    tel.seq = static_cast<std::uint64_t>(i);
    tel.t_ns = t;
    tel.state = zenith_acu_kStateHolding;
    tel.commanded_boresight[2] = 1.0;
    tel.beta_estimate[2] = 1.0;
    tel.beta_estimate_valid = true;
    for (auto& state : tel.drive_state) state = 5;  // operation enabled
    d.telemetry.push_back(tel);
    zenith_plant_PlantTruth tr{};
    tr.seq = static_cast<std::uint64_t>(i);
    tr.t_ns = t + truth_offset_ns;
    tr.boresight_base[0] = std::sin(error_deg * kDegToRad);
    tr.boresight_base[2] = std::cos(error_deg * kDegToRad);
    for (auto& drive : tr.drives) {
      drive.target_joint_rad = 0.5;
      drive.statusword = 0x0237;  // operation enabled
    }
    d.truth.push_back(tr);
  }
  return d;
}

can::TimedFrame frame(std::uint32_t id, std::int64_t t) {
  can::TimedFrame f{};
  f.frame.id = id;
  f.t_ns = t;
  return f;
}

TEST(CaseMetrics, PointingErrorIsTheAngleBetweenTrueAndCommandedBoresight) {
  const auto m = metrics_of(run(100, 0.05), facts(), 0, 1000 * kMs);
  EXPECT_NEAR(m.at("pointing_error_rms_deg"), 0.05, 1e-9);
  EXPECT_NEAR(m.at("pointing_error_max_deg"), 0.05, 1e-9);
  EXPECT_NEAR(m.at("estimation_error_rms_deg"), 0.05, 1e-9);
  EXPECT_EQ(m.at("telemetry_lost"), 0.0);
  EXPECT_EQ(m.at("targets_outside_limits"), 0.0);
}

TEST(CaseMetrics, TheWindowSelectsSamplesAndOnlyPointingStatesCount) {
  Collected d = run(100, 0.05);
  for (int i = 50; i < 100; ++i) d.truth[static_cast<std::size_t>(i)].boresight_base[0] = 0.0;
  for (int i = 0; i < 10; ++i)
    d.telemetry[static_cast<std::size_t>(i)].state = zenith_acu_kStateStandby;
  const auto first = metrics_of(d, facts(), 0, 500 * kMs);
  EXPECT_NEAR(first.at("pointing_error_rms_deg"), 0.05, 1e-6);
  const auto second = metrics_of(d, facts(), 500 * kMs, 1000 * kMs);
  EXPECT_NEAR(second.at("pointing_error_max_deg"), 0.0, 1e-9);
  // Nothing pointing in the standby cycles: no pointing figures there.
  EXPECT_TRUE(std::isnan(metrics_of(d, facts(), 0, 100 * kMs).at("pointing_error_rms_deg")));
}

TEST(CaseMetrics, RealTimeTruthIsMatchedToTheNearestSampleWithinFiveMilliseconds) {
  EXPECT_NEAR(metrics_of(run(50, 0.1, 3 * kMs), facts(), 0, 500 * kMs).at("pointing_error_rms_deg"),
              0.1, 1e-9);
  std::vector<zenith_plant_PlantTruth> truth(2);
  truth[1].t_ns = 100 * kMs;
  EXPECT_EQ(truth_near(truth, 4 * kMs), &truth[0]);
  EXPECT_EQ(truth_near(truth, 96 * kMs), &truth[1]);
  EXPECT_EQ(truth_near(truth, 50 * kMs), nullptr);
  EXPECT_EQ(truth_near(truth, 106 * kMs), nullptr);
}

TEST(CaseMetrics, LostTelemetryIsCountedPerControllerRun) {
  Collected d = run(100, 0.0);
  d.telemetry.erase(d.telemetry.begin() + 20, d.telemetry.begin() + 23);  // 3 lost
  // A restarted controller numbers from 0 again: not a loss.
  for (std::size_t i = 60; i < d.telemetry.size(); ++i) d.telemetry[i].seq -= 63;
  d.telemetry.back().overruns = 2;
  const auto m = metrics_of(d, facts(), 0, 1000 * kMs);
  EXPECT_EQ(m.at("telemetry_lost"), 3.0);
  EXPECT_EQ(m.at("deadline_misses"), 2.0);
}

TEST(CaseMetrics, SettleTimeCountsFromTheLastCommand) {
  Collected d = run(300, 0.0);
  for (int i = 100; i < 150; ++i) d.truth[static_cast<std::size_t>(i)].boresight_base[0] = 0.01;
  d.commands = {{zenith_acu_kCommandPointTo, 100 * 10 * kMs, 0, 90, {}}};
  EXPECT_NEAR(metrics_of(d, facts(), 0, 3000 * kMs).at("settle_time_s"), 0.49, 1e-9);
}

TEST(CaseMetrics, SyncJitterTargetLatencyAndMissedTargetsComeFromTheBus) {
  Collected d = run(300, 0.0);
  for (int i = 0; i < 300; ++i) {
    const std::int64_t sync = i * 10 * kMs + (i == 200 ? 300'000 : 0);  // one SYNC 300 us late
    d.frames.push_back(frame(0x080, sync));
    for (std::uint32_t node = 1; node <= 3; ++node) {
      if (i == 250 && node == 2) continue;  // drive 2 misses a target
      d.frames.push_back(frame(0x200 + node, sync + 400'000 + node * 100'000));
    }
  }
  const auto m = metrics_of(d, facts(), 0, 3000 * kMs);
  EXPECT_NEAR(m.at("sync_jitter_max_us"), 300.0, 1e-6);
  EXPECT_NEAR(m.at("target_latency_max_us"), 700.0, 1e-6);
  EXPECT_EQ(m.at("targets_missed"), 1.0);
}

TEST(CaseMetrics, FaultDetectionAndSafeStateFromTheFirstFault) {
  Collected d = run(100, 0.0);
  d.fault_ns = {500 * kMs};
  d.telemetry[53].faults = 1;
  for (std::size_t i = 54; i < d.telemetry.size(); ++i) {
    d.telemetry[i].faults = 1;
    d.telemetry[i].reaction = 1;
  }
  const auto m = metrics_of(d, facts(), 0, 1000 * kMs);
  EXPECT_NEAR(m.at("fault_detect_ms"), 30.0, 1e-9);
  EXPECT_NEAR(m.at("safe_state_ms"), 40.0, 1e-9);
}

TEST(CaseMetrics, FaultLatchesCountEachEntryIntoTheFaultState) {
  Collected d = run(100, 0.0);
  EXPECT_EQ(metrics_of(d, facts(), 0, 1000 * kMs).at("fault_latches"), 0.0);
  for (std::size_t i = 20; i < 30; ++i) d.telemetry[i].state = zenith_acu_kStateFault;
  for (std::size_t i = 60; i < 62; ++i) d.telemetry[i].state = zenith_acu_kStateFault;
  EXPECT_EQ(metrics_of(d, facts(), 0, 1000 * kMs).at("fault_latches"), 2.0);
  // The window: a latch that began before it counts once if the window starts inside it.
  EXPECT_EQ(metrics_of(d, facts(), 250 * kMs, 1000 * kMs).at("fault_latches"), 2.0);
  EXPECT_EQ(metrics_of(d, facts(), 300 * kMs, 1000 * kMs).at("fault_latches"), 1.0);
}

TEST(CaseMetrics, TrackErrorIsTheCommandedDirectionAgainstWhatTheBenchAsked) {
  Collected d = run(100, 0.0);
  for (auto& t : d.telemetry) {
    t.commanded_az_deg = 90.0;
    t.commanded_el_deg = 45.0 + (t.t_ns >= 500 * kMs ? 0.5 : 0.0);
  }
  // A table from 45° to 46° elevation over 0.2..1.0 s.
  d.commands = {{zenith_acu_kCommandProgramTrack,
                 0,
                 0,
                 0,
                 {{200 * kMs, 90.0, 45.0}, {1000 * kMs, 90.0, 46.0}}}};
  const auto m = metrics_of(d, facts(), 0, 1000 * kMs);
  EXPECT_NEAR(m.at("track_error_max_deg"), 0.4875, 1e-3);  // at 0.99 s: 45.5 against 45.9875
  // Before the table starts there is no reference.
  EXPECT_TRUE(std::isnan(metrics_of(d, facts(), 0, 200 * kMs).at("track_error_max_deg")));
  double ref[3];
  ASSERT_TRUE(reference_at(d.commands, 600 * kMs, ref));
  EXPECT_NEAR(std::asin(ref[2]) * 180.0 / M_PI, 45.5, 1e-3);
  const std::vector<Command> point{{zenith_acu_kCommandPointTo, 0, 90.0, 0.0, {}}};
  ASSERT_TRUE(reference_at(point, 10, ref));
  EXPECT_NEAR(ref[0], 1.0, 1e-12);  // east
}

TEST(CaseMetrics, TargetsOutsideTheJointRangeAreCounted) {
  Collected d = run(10, 0.0);
  d.truth[4].drives[1].target_joint_rad = 1.2;
  d.truth[5].drives[0].target_joint_rad = 0.05;
  d.truth[6].drives[2].target_joint_rad = 0.0;
  d.truth[6].drives[2].statusword = 0x0240;  // switch on disabled: the target is not followed
  EXPECT_EQ(metrics_of(d, facts(), 0, 100 * kMs).at("targets_outside_limits"), 2.0);
}

}  // namespace
}  // namespace zenith::bench
