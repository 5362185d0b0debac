#include "controller/realtime/cycle_timing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>

#include "tools/testing/allocation_counter.hpp"

namespace zenith::ctl {
namespace {

constexpr std::int64_t kUs = 1'000;
constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kCycleNs = 10 * kMs;
constexpr double kBound = 1.0 / 128.0;  // the header's error bound

// Cycle k of a steady loop: due at k·10 ms, awake latency later, working for compute.
CycleSample cycle(std::int64_t k, std::int64_t latency_ns = 20 * kUs,
                  std::int64_t compute_ns = 500 * kUs) {
  CycleSample s;
  s.deadline_ns = k * kCycleNs;
  s.woke_ns = s.deadline_ns + latency_ns;
  s.compute_start_ns = s.woke_ns + 1 * kUs;
  s.compute_end_ns = s.compute_start_ns + compute_ns;
  return s;
}

TEST(LatencyHistogram, RepresentativeIsWithinTheBoundFrom100NsTo10S) {
  double worst = 0.0;
  for (double v = 100.0; v <= 1e10; v *= 1.0007) {
    const auto value_ns = static_cast<std::int64_t>(v);
    const auto rep_ns = LatencyHistogram::representative_ns(value_ns);
    const double error = std::abs(static_cast<double>(rep_ns - value_ns)) / v;
    worst = std::max(worst, error);
    ASSERT_LE(error, kBound) << value_ns;
  }
  EXPECT_GT(worst, 0.5 * kBound);  // the bound is tight, not a loose over-estimate
  EXPECT_EQ(LatencyHistogram::representative_ns(127), 127);  // 1 ns buckets: exact
}

TEST(LatencyHistogram, UniformOneToThousandMicroseconds) {
  auto h = std::make_unique<LatencyHistogram>();
  for (std::int64_t v = 1 * kUs; v <= 1000 * kUs; v += 100) h->record(v);  // 9991 values
  const Quantiles q = h->quantiles();
  EXPECT_EQ(q.count, 9991u);
  EXPECT_EQ(q.min_ns, 1 * kUs);
  EXPECT_EQ(q.max_ns, 1000 * kUs);
  EXPECT_EQ(q.mean_ns, 500'500);  // exact, not from the buckets
  EXPECT_NEAR(static_cast<double>(q.p50_ns), 500.0 * kUs, 0.01 * 500.0 * kUs);
  EXPECT_NEAR(static_cast<double>(q.p99_ns), 990.0 * kUs, 0.01 * 990.0 * kUs);
  EXPECT_NEAR(static_cast<double>(q.p999_ns), 999.0 * kUs, 0.01 * 999.0 * kUs);
  EXPECT_EQ(q.below_range + q.above_range + q.negative, 0u);
}

TEST(LatencyHistogram, RandomUniformQuantilesWithinOnePercent) {
  auto h = std::make_unique<LatencyHistogram>();
  std::mt19937_64 rng(42);
  std::uniform_int_distribution<std::int64_t> us(1 * kUs, 1000 * kUs);
  for (int i = 0; i < 200'000; ++i) h->record(us(rng));
  const Quantiles q = h->quantiles();
  EXPECT_NEAR(static_cast<double>(q.p50_ns), 500.0 * kUs, 0.01 * 500.0 * kUs);
  EXPECT_NEAR(static_cast<double>(q.p99_ns), 990.0 * kUs, 0.01 * 990.0 * kUs);
}

TEST(LatencyHistogram, RanksAreCeilOfPTimesCount) {
  auto h = std::make_unique<LatencyHistogram>();
  for (std::int64_t v = 1; v <= 100; ++v) h->record(v * kMs);
  const Quantiles q = h->quantiles();
  EXPECT_NEAR(static_cast<double>(q.p50_ns), 50.0 * kMs, kBound * 50.0 * kMs);
  EXPECT_NEAR(static_cast<double>(q.p99_ns), 99.0 * kMs, kBound * 99.0 * kMs);
  EXPECT_EQ(q.p999_ns, 100 * kMs);  // the top bucket's midpoint, clamped to the exact max
}

TEST(LatencyHistogram, OutOfRangeAndNegativeValuesClampAndAreCounted) {
  auto h = std::make_unique<LatencyHistogram>();
  h->record(-5'000);                        // woke early: recorded as 0
  h->record(40);                            // under 100 ns
  h->record(3 * LatencyHistogram::kMaxNs);  // over 10 s
  h->record(1 * kMs);
  const Quantiles q = h->quantiles();
  EXPECT_EQ(q.count, 4u);
  EXPECT_EQ(q.negative, 1u);
  EXPECT_EQ(q.below_range, 2u);
  EXPECT_EQ(q.above_range, 1u);
  EXPECT_EQ(q.min_ns, 0);
  EXPECT_EQ(q.max_ns, 3 * LatencyHistogram::kMaxNs);                // exact, not clamped
  EXPECT_EQ(q.p50_ns, LatencyHistogram::kMinNs);                    // rank 2: the lowest bucket
  EXPECT_NEAR(static_cast<double>(q.p99_ns), 1e10, 1e10 * kBound);  // the top bucket
  EXPECT_EQ(q.mean_ns, (0 + 40 + 3 * LatencyHistogram::kMaxNs + kMs + 2) / 4);
}

TEST(LatencyHistogram, SingleValueIsReportedExactly) {
  auto h = std::make_unique<LatencyHistogram>();
  h->record(12'345);
  const Quantiles q = h->quantiles();
  EXPECT_EQ(q.p50_ns, 12'345);  // clamped to [min, max]
  EXPECT_EQ(q.p999_ns, 12'345);
}

TEST(LatencyHistogram, EmptyIsAllZero) {
  const Quantiles q = std::make_unique<LatencyHistogram>()->quantiles();
  EXPECT_EQ(q.count, 0u);
  EXPECT_EQ(q.p50_ns, 0);
  EXPECT_EQ(q.max_ns, 0);
  EXPECT_EQ(q.mean_ns, 0);
}

TEST(CycleTiming, RejectsANonPositiveCycle) {
  EXPECT_THROW(CycleTiming(0), std::invalid_argument);
  EXPECT_THROW(CycleTiming(-kCycleNs), std::invalid_argument);
}

TEST(CycleTiming, FiguresOfOneCycle) {
  CycleTiming t(kCycleNs);
  const CycleFigures f = t.add(cycle(1, 30 * kUs, 700 * kUs));
  EXPECT_EQ(f.wake_latency_ns, 30 * kUs);
  EXPECT_EQ(f.compute_ns, 700 * kUs);
  EXPECT_EQ(f.period_ns, 0);  // first cycle
  EXPECT_FALSE(f.overrun);
}

TEST(CycleTiming, PeriodFromConsecutiveWakes) {
  CycleTiming t(kCycleNs);
  t.add(cycle(1, 10 * kUs));
  EXPECT_EQ(t.add(cycle(2, 40 * kUs)).period_ns, kCycleNs + 30 * kUs);
  EXPECT_EQ(t.add(cycle(3, 15 * kUs)).period_ns, kCycleNs - 25 * kUs);
  const CycleTiming::Summary s = t.summary();
  EXPECT_EQ(s.cycles, 3u);
  EXPECT_EQ(s.period.count, 2u);  // the first cycle has no period
  EXPECT_EQ(s.period.min_ns, kCycleNs - 25 * kUs);
  EXPECT_EQ(s.period.max_ns, kCycleNs + 30 * kUs);
  EXPECT_EQ(s.wake_latency.count, 3u);
  EXPECT_EQ(s.wake_latency.max_ns, 40 * kUs);
}

TEST(CycleTiming, OverrunIsMissingTheNextDeadline) {
  CycleTiming t(kCycleNs);
  CycleSample s = cycle(1);
  s.compute_end_ns = s.deadline_ns + kCycleNs;  // ends exactly on the next deadline
  EXPECT_FALSE(t.add(s).overrun);
  s = cycle(2);
  s.compute_end_ns = s.deadline_ns + kCycleNs + 1;
  EXPECT_TRUE(t.add(s).overrun);
  // Long compute that still ends before the next deadline is not an overrun...
  EXPECT_FALSE(t.add(cycle(3, 10 * kUs, 9 * kMs)).overrun);
  // ...but a late wake plus ordinary compute can be.
  EXPECT_TRUE(t.add(cycle(4, 9'800 * kUs, 500 * kUs)).overrun);
  EXPECT_EQ(t.summary().overruns, 2u);
}

TEST(CycleTiming, EarlyWakeIsNegativeLatencyCountedAndClamped) {
  CycleTiming t(kCycleNs);
  EXPECT_EQ(t.add(cycle(1, -2 * kUs)).wake_latency_ns, -2 * kUs);
  const CycleTiming::Summary s = t.summary();
  EXPECT_EQ(s.wake_latency.negative, 1u);
  EXPECT_EQ(s.wake_latency.min_ns, 0);
}

TEST(CycleTiming, SkippedCyclesAddUp) {
  CycleTiming t(kCycleNs);
  t.note_skipped_cycles(2);
  t.note_skipped_cycles(0);
  t.note_skipped_cycles(3);
  const CycleTiming::Summary s = t.summary();
  EXPECT_EQ(s.skipped, 5u);
  EXPECT_EQ(s.cycles, 0u);
}

TEST(CycleTiming, ResetForgetsEverythingIncludingThePreviousWake) {
  CycleTiming t(kCycleNs);
  for (int k = 1; k <= 10; ++k) t.add(cycle(k, 10 * kUs, 11 * kMs));  // all overruns
  t.note_skipped_cycles(4);
  t.reset();
  CycleTiming::Summary s = t.summary();
  EXPECT_EQ(s.cycles, 0u);
  EXPECT_EQ(s.overruns, 0u);
  EXPECT_EQ(s.skipped, 0u);
  EXPECT_EQ(s.wake_latency.count + s.compute.count + s.period.count, 0u);
  EXPECT_EQ(t.add(cycle(20)).period_ns, 0);  // a first cycle again
  s = t.summary();
  EXPECT_EQ(s.compute.max_ns, 500 * kUs);
  EXPECT_EQ(s.period.count, 0u);
}

TEST(CycleTiming, GarbageTimestampsDoNotOverflow) {
  CycleTiming t(kCycleNs);
  CycleSample s;
  s.deadline_ns = INT64_MAX;
  s.woke_ns = INT64_MIN;
  s.compute_start_ns = INT64_MAX;
  s.compute_end_ns = INT64_MIN;
  t.add(s);  // UBSan would abort on a signed overflow
  t.add(cycle(1));
  EXPECT_EQ(t.summary().cycles, 2u);
}

TEST(CycleTiming, AddAndSummaryAllocateNothing) {
  auto t = std::make_unique<CycleTiming>(kCycleNs);  // allocation before the count starts
  std::int64_t sink = 0;
  const long before = zenith::testing::allocation_count();
  for (int k = 1; k <= 1000; ++k) {
    const CycleFigures f = t->add(cycle(k, (k % 50) * kUs, (k % 900) * kUs));
    sink += f.period_ns;
    if (k % 100 == 0) t->note_skipped_cycles(1);
  }
  const CycleTiming::Summary s = t->summary();
  t->reset();
  EXPECT_EQ(zenith::testing::allocation_count(), before);
  EXPECT_EQ(s.cycles, 1000u);
  EXPECT_EQ(s.skipped, 10u);
  EXPECT_GT(sink, 0);
}

}  // namespace
}  // namespace zenith::ctl
