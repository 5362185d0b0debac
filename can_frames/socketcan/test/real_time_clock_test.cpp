// The real-time clock and the REALTIME -> MONOTONIC conversion: these run on any kernel.
// Timing on shared machines jitters by milliseconds: bounds below are "not early" and loose
// upper bounds only.
#include <gtest/gtest.h>

#include <ctime>

#include "can_frames/bus/real_time_clock.hpp"
#include "can_frames/socketcan/realtime_to_monotonic.hpp"
#include "can_frames/socketcan/test/vcan_test_support.hpp"
#include "tools/testing/allocation_counter.hpp"

namespace zenith::can {
namespace {

constexpr std::int64_t kMs = 1'000'000;

std::int64_t read_ns(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

TEST(RealTimeClock, NowIsMonotonicAndOnClockMonotonic) {
  RealTimeClock clock;
  const std::int64_t before = read_ns(CLOCK_MONOTONIC);
  std::int64_t previous = clock.now_ns();
  for (int i = 0; i < 10'000; ++i) {
    const std::int64_t now = clock.now_ns();
    ASSERT_GE(now, previous);
    previous = now;
  }
  const std::int64_t after = read_ns(CLOCK_MONOTONIC);
  EXPECT_GE(previous, before);
  EXPECT_LE(previous, after);
}

TEST(RealTimeClock, SleepUntilThePastReturnsAtOnce) {
  RealTimeClock clock;
  for (const std::int64_t t :
       {clock.now_ns() - 1'000 * kMs, std::int64_t{0}, std::int64_t{-5}, clock.now_ns()}) {
    const std::int64_t start = clock.now_ns();
    EXPECT_EQ(clock.sleep_until(t), BusStatus::kOk);
    EXPECT_LT(clock.now_ns() - start, 100 * kMs) << "should not sleep at all";
  }
}

TEST(RealTimeClock, SleepUntilIsNeverEarly) {
  RealTimeClock clock;
  for (int i = 0; i < 5; ++i) {
    const std::int64_t deadline = clock.now_ns() + 3 * kMs;
    EXPECT_EQ(clock.sleep_until(deadline), BusStatus::kOk);
    EXPECT_GE(clock.now_ns(), deadline);
  }
}

TEST(RealTimeClock, SignalsDoNotCutTheSleepShort) {
  RealTimeClock clock;
  const vcan_test::PeriodicSignal signal(2 * kMs);
  const std::int64_t deadline = clock.now_ns() + 40 * kMs;
  EXPECT_EQ(clock.sleep_until(deadline), BusStatus::kOk);
  EXPECT_GE(clock.now_ns(), deadline);
  EXPECT_GT(vcan_test::PeriodicSignal::delivered(), 0) << "the EINTR path was not exercised";
}

TEST(RealTimeClock, DoesNotAllocate) {
  RealTimeClock clock;
  const long before = zenith::testing::allocation_count();
  for (int i = 0; i < 100; ++i) {
    clock.sleep_until(clock.now_ns() + 10'000);
  }
  EXPECT_EQ(zenith::testing::allocation_count(), before);
}

TEST(RealtimeToMonotonic, ConvertsTheWallClockToMonotonicWithinItsUncertainty) {
  RealtimeToMonotonic conversion;
  EXPECT_GT(conversion.uncertainty_ns(), 0);
  EXPECT_LT(conversion.uncertainty_ns(), 1 * kMs) << "three clock reads should take microseconds";
  for (int i = 0; i < 100; ++i) {
    const std::int64_t mono_before = read_ns(CLOCK_MONOTONIC);
    const std::int64_t real = read_ns(CLOCK_REALTIME);
    const std::int64_t mono_after = read_ns(CLOCK_MONOTONIC);
    const std::int64_t converted = conversion.to_monotonic_ns(real);
    // Loose by 1 ms: NTP may slew both clocks, not their offset, but a step could land here.
    EXPECT_GE(converted, mono_before - conversion.uncertainty_ns() - 1 * kMs);
    EXPECT_LE(converted, mono_after + conversion.uncertainty_ns() + 1 * kMs);
  }
}

TEST(RealtimeToMonotonic, RefreshesWhenDue) {
  RealtimeToMonotonic conversion(0);  // every call is due
  const std::int64_t offset = conversion.offset_ns();
  conversion.refresh_if_due(read_ns(CLOCK_MONOTONIC));
  // Same clocks, re-measured: the offset moves by no more than the measurement error.
  EXPECT_NEAR(static_cast<double>(conversion.offset_ns()), static_cast<double>(offset), 1e6);
}

}  // namespace
}  // namespace zenith::can
