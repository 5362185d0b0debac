#include "bench/run/record_coverage.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace zenith::bench {
namespace {

constexpr std::int64_t kCycleNs = 10'000'000;
// The last sample of a complete record is within a cycle of the end, and the bench stops
// reading a little after it: two cycles' slack.
constexpr std::int64_t kTailSlackNs = 2 * kCycleNs;

double missing_samples(std::int64_t gap_ns, std::int64_t period_ns) {
  return std::max(0.0,
                  std::round(static_cast<double>(gap_ns) / static_cast<double>(period_ns)) - 1);
}

}  // namespace

RecordCoverage record_coverage(const Collected& d, std::int64_t end_ns,
                               std::int64_t truth_period_ns, bool controller_up_at_end) {
  RecordCoverage c;
  const double end_s = static_cast<double>(end_ns) * 1e-9;
  if (d.truth.empty()) {
    c.problems.push_back(
        fmt::format("the plant's truth is empty: nothing judges the {} s case", end_s));
    c.truth_lost = std::floor(static_cast<double>(end_ns) / static_cast<double>(truth_period_ns));
    c.truth_gap_max_ms = static_cast<double>(end_ns) * 1e-6;
  } else {
    std::int64_t worst_gap = 0, worst_at = 0;
    for (std::size_t i = 1; i < d.truth.size(); ++i) {
      const std::int64_t gap = d.truth[i].t_ns - d.truth[i - 1].t_ns;
      if (gap > truth_period_ns + truth_period_ns / 2)
        c.truth_lost += missing_samples(gap, truth_period_ns);
      if (gap > worst_gap) {
        worst_gap = gap;
        worst_at = d.truth[i - 1].t_ns;
      }
    }
    const std::int64_t last = d.truth.back().t_ns;
    const std::int64_t tail = end_ns - last;
    if (tail > kTailSlackNs) c.truth_lost += missing_samples(tail, truth_period_ns);
    c.truth_gap_max_ms = static_cast<double>(std::max(worst_gap, tail)) * 1e-6;
    if (worst_gap > kMaxTruthGapNs) {
      c.problems.push_back(fmt::format("the plant's truth has a {:.0f} ms gap from {:.3f} s",
                                       static_cast<double>(worst_gap) * 1e-6,
                                       static_cast<double>(worst_at) * 1e-9));
    }
    if (tail > kMaxTruthGapNs) {
      c.problems.push_back(fmt::format("the plant's truth ends at {:.3f} s of the {} s case",
                                       static_cast<double>(last) * 1e-9, end_s));
    }
  }
  if (controller_up_at_end) {
    const std::int64_t last = d.telemetry.empty() ? 0 : d.telemetry.back().t_ns;
    const std::int64_t tail = end_ns - last;
    if (tail > kTailSlackNs)
      c.telemetry_tail_lost = static_cast<double>((tail - kTailSlackNs) / kCycleNs);
  }
  return c;
}

}  // namespace zenith::bench
