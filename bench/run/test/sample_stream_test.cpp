// A decimated record reads every sample and keeps one per every_s: the lost samples are counted
// before decimation (none lost uncounted), the kept ones are those at the grid and the last of
// each controller run, and the coverage and metrics of a decimated run come from the counts.
#include "bench/run/sample_stream.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "bench/run/case_metrics.hpp"
#include "bench/run/record_coverage.hpp"

namespace zenith::bench {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kS = 1'000'000'000;

// Telemetry of one controller run: seq 0.. at 10 ms from `from_ns`, `count` of them, less the
// seqs in `lost`.
std::vector<zenith_acu_AcuTelemetry> telemetry_run(std::int64_t from_ns, int count,
                                                   const std::vector<int>& lost = {}) {
  std::vector<zenith_acu_AcuTelemetry> out;
  for (int i = 0; i < count; ++i) {
    if (std::find(lost.begin(), lost.end(), i) != lost.end()) continue;
    zenith_acu_AcuTelemetry s{};
    s.seq = static_cast<std::uint64_t>(i);
    s.t_ns = from_ns + i * 10 * kMs;
    s.overruns = static_cast<std::uint64_t>(i);  // a counter: the run's last value matters
    out.push_back(s);
  }
  return out;
}

std::vector<zenith_plant_PlantTruth> truth_from(std::int64_t from_ns, std::int64_t to_ns) {
  std::vector<zenith_plant_PlantTruth> out;
  for (std::int64_t t = from_ns; t < to_ns; t += 10 * kMs) {
    zenith_plant_PlantTruth s{};
    s.seq = static_cast<std::uint64_t>(t / (10 * kMs));
    s.t_ns = t;
    out.push_back(s);
  }
  return out;
}

std::vector<std::int64_t> times_of(const auto& samples) {
  std::vector<std::int64_t> t;
  for (const auto& s : samples) t.push_back(s.t_ns);
  return t;
}

TEST(SampleStream, KeepsTheFirstSampleAtOrAfterEachMultipleAndTheLast) {
  RecordStreams streams(1 * kS, 0, INT64_MAX, 10 * kMs);
  std::vector<zenith_plant_PlantTruth> kept_truth;
  std::vector<zenith_acu_AcuTelemetry> kept_telemetry;
  // Read in takes of uneven sizes, as the DDS thread does.
  const auto truth = truth_from(0, 3005 * kMs);
  streams.add_truth({truth.begin(), truth.begin() + 7}, kept_truth);
  streams.add_truth({truth.begin() + 7, truth.end()}, kept_truth);
  // The sample at 1 s is lost: the next one keeps its place.
  auto telemetry = telemetry_run(10 * kMs, 300, {99});
  streams.add_telemetry(telemetry, kept_telemetry);
  streams.flush(kept_telemetry, kept_truth);
  EXPECT_EQ(times_of(kept_truth), (std::vector<std::int64_t>{0, 1 * kS, 2 * kS, 3 * kS}));
  EXPECT_EQ(times_of(kept_telemetry),
            (std::vector<std::int64_t>{10 * kMs, 1010 * kMs, 2 * kS, 3 * kS}));
  const StreamCounts counts = streams.counts();
  EXPECT_EQ(counts.telemetry_lost, 1);
  EXPECT_EQ(counts.telemetry_last_ns, 3 * kS);
  EXPECT_EQ(counts.truth.samples, truth.size());
  EXPECT_EQ(counts.truth.lost, 0);
}

TEST(SampleStream, CountsEveryLostSampleBeforeDecimating) {
  RecordStreams streams(1 * kS, 0, INT64_MAX, 10 * kMs);
  std::vector<zenith_acu_AcuTelemetry> kept;
  std::vector<zenith_plant_PlantTruth> kept_truth;
  // Lost: between kept samples (5, 6), at the grid (100), the run's first ones (0, 1).
  streams.add_telemetry(telemetry_run(0, 250, {0, 1, 5, 6, 100}), kept);
  // A restart: the new run numbers from 0 again, and lost its seq 3.
  streams.add_telemetry(telemetry_run(3 * kS, 150, {3}), kept);
  auto truth = truth_from(0, 4 * kS);
  truth.erase(truth.begin() + 150, truth.begin() + 153);  // 3 samples, none at the grid
  truth.erase(truth.begin() + 197);                       // the one at 2 s
  streams.add_truth(truth, kept_truth);
  streams.flush(kept, kept_truth);
  const StreamCounts counts = streams.counts();
  EXPECT_EQ(counts.telemetry_lost, 6);
  EXPECT_EQ(counts.truth.lost, 4);
  EXPECT_EQ(counts.truth.worst_gap_ns, 40 * kMs);
  EXPECT_EQ(counts.truth.worst_at_ns, 1490 * kMs);
  // The first run's last sample (seq 249) is kept: its counters' final values.
  const auto run_end =
      std::find_if(kept.begin(), kept.end(), [](const auto& s) { return s.seq == 249; });
  ASSERT_NE(run_end, kept.end());
  EXPECT_EQ(run_end->overruns, 249u);
  EXPECT_EQ(kept.back().seq, 149u);
  // Full-rate loss counting over what was kept would see hundreds "lost": the stream's count is
  // what the metrics report.
  Collected d;
  d.telemetry = kept;
  d.truth = kept_truth;
  d.stream = counts;
  d.record.every_s = 1.0;
  d.record.bus_log = false;
  const auto m = metrics_of(d, PlantFacts{}, TargetOracle(TestCase{}), 0, 5 * kS);
  EXPECT_EQ(m.at("telemetry_lost"), 6);
  EXPECT_EQ(m.at("deadline_misses"), 249 + 149);
  const RecordCoverage coverage = record_coverage(d, 4 * kS, 10 * kMs, false);
  EXPECT_EQ(coverage.truth_lost, 4);
  EXPECT_NEAR(coverage.truth_gap_max_ms, 40, 1e-9);
  EXPECT_TRUE(coverage.problems.empty());
}

TEST(SampleStream, AFaultLatchBetweenKeptSamplesIsCounted) {
  RecordStreams streams(1 * kS, 0, INT64_MAX, 10 * kMs);
  std::vector<zenith_acu_AcuTelemetry> kept;
  std::vector<zenith_plant_PlantTruth> kept_truth;
  auto telemetry = telemetry_run(0, 400);
  for (int i = 0; i < 400; ++i) telemetry[i].state = zenith_acu_kStateHolding;
  for (int i = 120; i < 123; ++i) telemetry[i].state = zenith_acu_kStateFault;  // 30 ms
  for (int i = 250; i < 310; ++i) telemetry[i].state = zenith_acu_kStateFault;  // over 3 s
  streams.add_telemetry(telemetry, kept);
  streams.flush(kept, kept_truth);
  Collected d;
  d.telemetry = kept;
  d.stream = streams.counts();
  d.record.every_s = 1.0;
  const auto latches = [&](std::int64_t from, std::int64_t to) {
    return metrics_of(d, PlantFacts{}, TargetOracle(TestCase{}), from, to).at("fault_latches");
  };
  EXPECT_EQ(latches(0, 4 * kS), 2);
  EXPECT_EQ(latches(0, 2 * kS), 1);
  EXPECT_EQ(latches(2900 * kMs, 4 * kS), 1);  // in its fault state when the window opens
  EXPECT_EQ(latches(3200 * kMs, 4 * kS), 0);
  // Of the kept samples alone, the 30 ms one is not there.
  d.stream.reset();
  EXPECT_EQ(latches(0, 4 * kS), 1);
}

TEST(SampleStream, SamplesFromTheEndOnAreNeitherReadNorKept) {
  RecordStreams streams(1 * kS, 0, 2 * kS, 10 * kMs);
  std::vector<zenith_acu_AcuTelemetry> kept;
  std::vector<zenith_plant_PlantTruth> kept_truth;
  streams.add_truth(truth_from(0, 2500 * kMs), kept_truth);
  streams.flush(kept, kept_truth);
  EXPECT_EQ(times_of(kept_truth), (std::vector<std::int64_t>{0, 1 * kS, 1990 * kMs}));
  EXPECT_EQ(streams.counts().truth.last_ns, 1990 * kMs);
}

TEST(SampleStream, WhatTheRecordDidNotKeepIsNaN) {
  Collected d;
  d.truth = truth_from(0, 3 * kS);
  d.telemetry = telemetry_run(0, 300);
  for (std::int64_t t = 0; t < 3 * kS; t += 10 * kMs) {
    can::TimedFrame sync{};
    sync.t_ns = t;
    sync.frame.id = 0x080;
    d.frames.push_back(sync);
  }
  const auto full = metrics_of(d, PlantFacts{}, TargetOracle(TestCase{}), 0, 3 * kS);
  EXPECT_TRUE(std::isfinite(full.at("bus_load")));
  EXPECT_TRUE(std::isfinite(full.at("sync_lost")));
  EXPECT_TRUE(std::isfinite(full.at("targets_outside_limits")));
  d.record.bus_log = false;  // as if the frames were there: the record says they are not
  auto m = metrics_of(d, PlantFacts{}, TargetOracle(TestCase{}), 0, 3 * kS);
  EXPECT_TRUE(std::isnan(m.at("bus_load")));
  EXPECT_TRUE(std::isnan(m.at("sync_lost")));
  EXPECT_TRUE(std::isfinite(m.at("targets_outside_limits")));
  d.record.every_s = 1.0;
  m = metrics_of(d, PlantFacts{}, TargetOracle(TestCase{}), 0, 3 * kS);
  EXPECT_TRUE(std::isnan(m.at("targets_outside_limits")));
  EXPECT_TRUE(std::isnan(m.at("pointing_error_max_deg")));
  EXPECT_TRUE(std::isnan(m.at("compute_p99_us")));
  EXPECT_EQ(m.at("telemetry_lost"), 0);  // counted: stays
}

}  // namespace
}  // namespace zenith::bench
