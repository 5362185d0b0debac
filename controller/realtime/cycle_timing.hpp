// Per-cycle timing statistics of the controller's 10 ms loop: wake-up latency, compute time and
// period, with quantiles from fixed log-linear histograms. Everything lives inside the object:
// no allocation at all, no locks, add() and summary() are noexcept.
//
// Not thread-safe: the loop thread owns a CycleTiming and calls add() once per cycle; another
// thread that wants the figures gets a copy of summary() through the loop's own hand-over.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace zenith::ctl {

/// Quantiles of one histogram, all in ns. min_ns, max_ns and mean_ns are exact; p50/p99/p999
/// come from the buckets (see LatencyHistogram for the error bound) and are clamped to
/// [min_ns, max_ns]. The p-quantile is the smallest recorded value with at least ceil(p·count)
/// values at or below it. All zero when count is 0.
struct Quantiles {
  std::uint64_t count = 0;
  std::uint64_t below_range = 0;  ///< values under kMinNs (negative ones included)
  std::uint64_t above_range = 0;  ///< values over kMaxNs
  std::uint64_t negative = 0;     ///< values under 0 (a clock that woke early), recorded as 0
  std::int64_t min_ns = 0;
  std::int64_t p50_ns = 0;
  std::int64_t p99_ns = 0;
  std::int64_t p999_ns = 0;
  std::int64_t max_ns = 0;
  std::int64_t mean_ns = 0;  ///< rounded to the nearest ns
};

/// A fixed log-linear (HdrHistogram-like) histogram of durations in ns.
///
/// Error bound: from kMinNs = 100 ns to kMaxNs = 10 s a reported quantile is within 1/128
/// (0.79 %) of a recorded value of the same rank. Below 128 ns the buckets are 1 ns wide
/// (exact); above, each power of two [2^e, 2^(e+1)) is split into 64 equal buckets of width
/// 2^(e-6) and a bucket reports its midpoint, at most half a width, 2^(e-7), from any value in
/// it. Values under kMinNs go to the kMinNs bucket and values over kMaxNs to the top bucket;
/// both are counted (below_range, above_range), and min/max/mean stay exact. 1803 buckets of
/// 8 bytes: 14.4 KiB.
class LatencyHistogram {
 public:
  static constexpr std::int64_t kMinNs = 100;
  static constexpr std::int64_t kMaxNs = 10'000'000'000;
  static constexpr std::size_t kBucketCount = 1803;  ///< bucket of kMaxNs + 1, checked in the .cpp

  void record(std::int64_t value_ns) noexcept;
  Quantiles quantiles() const noexcept;
  void reset() noexcept;

  /// What a quantile reports for a value of value_ns alone in its bucket (bucket midpoint,
  /// after the range clamp): the figure the error bound is about.
  static std::int64_t representative_ns(std::int64_t value_ns) noexcept;

 private:
  std::array<std::uint64_t, kBucketCount> counts_{};
  std::uint64_t count_ = 0;
  std::uint64_t below_range_ = 0;
  std::uint64_t above_range_ = 0;
  std::uint64_t negative_ = 0;
  std::int64_t min_ns_ = 0;
  std::int64_t max_ns_ = 0;
  std::uint64_t sum_ns_ = 0;  // unsigned: wraps instead of UB; 2^64 ns is 585 years of periods
};

/// One cycle's timestamps, all in ns on one monotonic clock (CLOCK_MONOTONIC or the bus's
/// virtual time).
struct CycleSample {
  std::int64_t deadline_ns = 0;       ///< when the cycle was due (the absolute sleep target)
  std::int64_t woke_ns = 0;           ///< when the loop thread actually woke
  std::int64_t compute_start_ns = 0;  ///< start of the cycle's work
  std::int64_t compute_end_ns = 0;    ///< end of the cycle's work
};

/// The figures of one cycle.
struct CycleFigures {
  std::int64_t wake_latency_ns = 0;  ///< woke - deadline; negative if the clock woke early
  std::int64_t compute_ns = 0;       ///< compute_end - compute_start
  std::int64_t period_ns = 0;        ///< woke - previous woke; 0 for the first cycle
  bool overrun = false;              ///< see CycleTiming::add
};

class CycleTiming {
 public:
  /// cycle_ns: the nominal period (10 ms for the ACU). Throws std::invalid_argument if <= 0.
  explicit CycleTiming(std::int64_t cycle_ns);

  /// Records one cycle. An overrun is a cycle whose work ended after the next cycle's deadline:
  /// compute_end_ns > deadline_ns + cycle_ns (ending exactly on it is not an overrun). The
  /// first cycle after construction or reset() has no period and adds none to the period
  /// histogram, which therefore holds cycles - 1 values.
  CycleFigures add(const CycleSample& s) noexcept;

  /// Deadlines the loop dropped to catch up after an overrun (not recorded as cycles).
  void note_skipped_cycles(std::uint64_t n) noexcept;

  struct Summary {
    std::uint64_t cycles = 0;
    std::uint64_t overruns = 0;
    std::uint64_t skipped = 0;
    Quantiles wake_latency;
    Quantiles compute;
    Quantiles period;
  };
  Summary summary() const noexcept;

  /// Forgets everything; the next add() is a first cycle again.
  void reset() noexcept;

  std::int64_t cycle_ns() const noexcept { return cycle_ns_; }

 private:
  std::int64_t cycle_ns_;
  bool have_previous_ = false;
  std::int64_t previous_woke_ns_ = 0;
  std::uint64_t cycles_ = 0;
  std::uint64_t overruns_ = 0;
  std::uint64_t skipped_ = 0;
  LatencyHistogram wake_latency_;
  LatencyHistogram compute_;
  LatencyHistogram period_;
};

}  // namespace zenith::ctl
