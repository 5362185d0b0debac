// A record covers a case when the truth runs to its end without holes; the controller's silent
// end is lost telemetry, unless the case's own crash left it down.
#include "bench/run/record_coverage.hpp"

#include <gtest/gtest.h>

namespace zenith::bench {
namespace {

constexpr std::int64_t kMs = 1'000'000;

Collected with_truth(std::int64_t from_ns, std::int64_t to_ns) {
  Collected d;
  for (std::int64_t t = from_ns; t <= to_ns; t += 10 * kMs) {
    zenith_plant_PlantTruth s{};
    s.t_ns = t;
    d.truth.push_back(s);
  }
  return d;
}

void add_telemetry(Collected& d, std::int64_t from_ns, std::int64_t to_ns) {
  for (std::int64_t t = from_ns; t <= to_ns; t += 10 * kMs) {
    zenith_acu_AcuTelemetry s{};
    s.t_ns = t;
    d.telemetry.push_back(s);
  }
}

TEST(RecordCoverage, AWholeRecordCoversTheCase) {
  Collected d = with_truth(0, 4990 * kMs);
  add_telemetry(d, 500 * kMs, 4990 * kMs);
  const RecordCoverage c = record_coverage(d, 5000 * kMs, 10 * kMs, true);
  EXPECT_TRUE(c.problems.empty());
  EXPECT_EQ(c.truth_lost, 0);
  EXPECT_EQ(c.telemetry_tail_lost, 0);
  EXPECT_NEAR(c.truth_gap_max_ms, 10, 1e-9);
}

TEST(RecordCoverage, ShortGapsAreCountedAndLongOnesAreNoVerdict) {
  Collected d = with_truth(0, 4990 * kMs);
  d.truth.erase(d.truth.begin() + 100, d.truth.begin() + 103);  // 3 samples: 40 ms
  RecordCoverage c = record_coverage(d, 5000 * kMs, 10 * kMs, false);
  EXPECT_EQ(c.truth_lost, 3);
  EXPECT_TRUE(c.problems.empty()) << c.problems.front();
  d.truth.erase(d.truth.begin() + 200, d.truth.begin() + 220);  // 20 samples: 210 ms
  c = record_coverage(d, 5000 * kMs, 10 * kMs, false);
  EXPECT_EQ(c.truth_lost, 23);
  ASSERT_EQ(c.problems.size(), 1u);
  EXPECT_EQ(c.problems[0], "the plant's truth has a 210 ms gap from 2.020 s");
}

TEST(RecordCoverage, TruthThatEndsEarlyOrNeverCameIsNoVerdict) {
  const RecordCoverage early =
      record_coverage(with_truth(0, 3000 * kMs), 5000 * kMs, 10 * kMs, false);
  ASSERT_EQ(early.problems.size(), 1u);
  EXPECT_EQ(early.problems[0], "the plant's truth ends at 3.000 s of the 5 s case");
  EXPECT_EQ(early.truth_lost, 199);
  const RecordCoverage none = record_coverage(Collected{}, 5000 * kMs, 10 * kMs, false);
  ASSERT_EQ(none.problems.size(), 1u);
  EXPECT_EQ(none.problems[0], "the plant's truth is empty: nothing judges the 5 s case");
}

TEST(RecordCoverage, ASilentControllerLosesTelemetryUnlessTheCaseKilledIt) {
  Collected d = with_truth(0, 4990 * kMs);
  add_telemetry(d, 500 * kMs, 2990 * kMs);
  // Meant to run to the end: 2 s without telemetry, the last 20 ms within the slack.
  EXPECT_EQ(record_coverage(d, 5000 * kMs, 10 * kMs, true).telemetry_tail_lost, 199);
  EXPECT_EQ(record_coverage(d, 5000 * kMs, 10 * kMs, false).telemetry_tail_lost, 0);
}

}  // namespace
}  // namespace zenith::bench
