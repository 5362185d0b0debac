#include "controller/realtime/cycle_timing.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>

namespace zenith::ctl {
namespace {

constexpr int kSubBucketBits = 6;                // 64 buckets per power of two: error <= 1/128
constexpr int kLinearBits = kSubBucketBits + 1;  // below 2^7 = 128 ns, 1 ns buckets

// HdrHistogram's layout: the top kLinearBits bits of a value pick its bucket.
constexpr std::size_t index_of(std::int64_t clamped_ns) noexcept {
  const auto v = static_cast<std::uint64_t>(clamped_ns);
  const int shift = std::max(0, static_cast<int>(std::bit_width(v)) - kLinearBits);
  return (static_cast<std::size_t>(shift) << kSubBucketBits) + static_cast<std::size_t>(v >> shift);
}

constexpr std::int64_t midpoint_of(std::size_t index) noexcept {
  if (index < (std::size_t{1} << kLinearBits)) return static_cast<std::int64_t>(index);
  const auto shift = static_cast<int>(index >> kSubBucketBits) - 1;
  const std::size_t sub =
      (index & ((std::size_t{1} << kSubBucketBits) - 1)) + (std::size_t{1} << kSubBucketBits);
  const auto lower = static_cast<std::int64_t>(sub) << shift;
  return lower + ((std::int64_t{1} << shift) >> 1);
}

static_assert(index_of(LatencyHistogram::kMaxNs) + 1 == LatencyHistogram::kBucketCount);
static_assert(index_of(127) == 127 && index_of(128) == 128 && index_of(255) == 191);
static_assert(midpoint_of(index_of(128)) == 129 && midpoint_of(index_of(1'000'000)) == 1'003'520);

// Differences of timestamps wrap instead of overflowing: garbage input must not be UB in the
// loop (C++20 defines the unsigned-to-signed conversion).
constexpr std::int64_t difference(std::int64_t a, std::int64_t b) noexcept {
  return static_cast<std::int64_t>(static_cast<std::uint64_t>(a) - static_cast<std::uint64_t>(b));
}

}  // namespace

void LatencyHistogram::record(std::int64_t value_ns) noexcept {
  if (value_ns < 0) {
    ++negative_;
    value_ns = 0;
  }
  if (count_ == 0) {
    min_ns_ = max_ns_ = value_ns;
  } else {
    min_ns_ = std::min(min_ns_, value_ns);
    max_ns_ = std::max(max_ns_, value_ns);
  }
  ++count_;
  sum_ns_ += static_cast<std::uint64_t>(value_ns);
  std::int64_t clamped_ns = value_ns;
  if (value_ns < kMinNs) {
    ++below_range_;
    clamped_ns = kMinNs;
  } else if (value_ns > kMaxNs) {
    ++above_range_;
    clamped_ns = kMaxNs;
  }
  ++counts_[index_of(clamped_ns)];
}

Quantiles LatencyHistogram::quantiles() const noexcept {
  Quantiles q;
  q.count = count_;
  q.below_range = below_range_;
  q.above_range = above_range_;
  q.negative = negative_;
  if (count_ == 0) return q;
  q.min_ns = min_ns_;
  q.max_ns = max_ns_;
  q.mean_ns = static_cast<std::int64_t>((sum_ns_ + count_ / 2) / count_);

  // Ranks ceil(p * count), in integers so that p99 of 100 values is the 99th exactly.
  const std::uint64_t rank_p50 = (count_ + 1) / 2;
  const std::uint64_t rank_p99 = (99 * count_ + 99) / 100;
  const std::uint64_t rank_p999 = (999 * count_ + 999) / 1000;
  const auto value_at = [&](std::size_t index) {
    return std::clamp(midpoint_of(index), min_ns_, max_ns_);
  };
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < kBucketCount && seen < rank_p999; ++i) {
    if (counts_[i] == 0) continue;
    const std::uint64_t before = seen;
    seen += counts_[i];
    if (before < rank_p50 && seen >= rank_p50) q.p50_ns = value_at(i);
    if (before < rank_p99 && seen >= rank_p99) q.p99_ns = value_at(i);
    if (before < rank_p999 && seen >= rank_p999) q.p999_ns = value_at(i);
  }
  return q;
}

void LatencyHistogram::reset() noexcept {
  counts_.fill(0);
  count_ = below_range_ = above_range_ = negative_ = 0;
  min_ns_ = max_ns_ = 0;
  sum_ns_ = 0;
}

std::int64_t LatencyHistogram::representative_ns(std::int64_t value_ns) noexcept {
  return midpoint_of(index_of(std::clamp(value_ns, kMinNs, kMaxNs)));
}

CycleTiming::CycleTiming(std::int64_t cycle_ns) : cycle_ns_(cycle_ns) {
  if (cycle_ns <= 0) throw std::invalid_argument("CycleTiming: cycle_ns must be positive");
}

CycleFigures CycleTiming::add(const CycleSample& s) noexcept {
  CycleFigures f;
  f.wake_latency_ns = difference(s.woke_ns, s.deadline_ns);
  f.compute_ns = difference(s.compute_end_ns, s.compute_start_ns);
  f.overrun = difference(s.compute_end_ns, s.deadline_ns) > cycle_ns_;
  if (have_previous_) {
    f.period_ns = difference(s.woke_ns, previous_woke_ns_);
    period_.record(f.period_ns);
  }
  have_previous_ = true;
  previous_woke_ns_ = s.woke_ns;
  ++cycles_;
  if (f.overrun) ++overruns_;
  wake_latency_.record(f.wake_latency_ns);
  compute_.record(f.compute_ns);
  return f;
}

void CycleTiming::note_skipped_cycles(std::uint64_t n) noexcept { skipped_ += n; }

CycleTiming::Summary CycleTiming::summary() const noexcept {
  Summary s;
  s.cycles = cycles_;
  s.overruns = overruns_;
  s.skipped = skipped_;
  s.wake_latency = wake_latency_.quantiles();
  s.compute = compute_.quantiles();
  s.period = period_.quantiles();
  return s;
}

void CycleTiming::reset() noexcept {
  have_previous_ = false;
  previous_woke_ns_ = 0;
  cycles_ = overruns_ = skipped_ = 0;
  wake_latency_.reset();
  compute_.reset();
  period_.reset();
}

}  // namespace zenith::ctl
