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
    // A decimated record counted the gaps as it read every sample; a full one has them all.
    GapCount gaps;
    if (d.stream) {
      gaps = d.stream->truth;
    } else {
      gaps.period_ns = truth_period_ns;
      for (const auto& s : d.truth) gaps.add(s.t_ns);
    }
    c.truth_lost = gaps.lost;
    const std::int64_t last = gaps.last_ns;
    const std::int64_t tail = end_ns - last;
    if (tail > kTailSlackNs) c.truth_lost += gaps.missing(tail);
    c.truth_gap_max_ms = static_cast<double>(std::max(gaps.worst_gap_ns, tail)) * 1e-6;
    if (gaps.worst_gap_ns > kMaxTruthGapNs) {
      c.problems.push_back(fmt::format("the plant's truth has a {:.0f} ms gap from {:.3f} s",
                                       static_cast<double>(gaps.worst_gap_ns) * 1e-6,
                                       static_cast<double>(gaps.worst_at_ns) * 1e-9));
    }
    if (tail > kMaxTruthGapNs) {
      c.problems.push_back(fmt::format("the plant's truth ends at {:.3f} s of the {} s case",
                                       static_cast<double>(last) * 1e-9, end_s));
    }
  }
  if (controller_up_at_end) {
    std::int64_t last = d.telemetry.empty() ? 0 : d.telemetry.back().t_ns;
    if (d.stream) last = std::max<std::int64_t>(0, d.stream->telemetry_last_ns);
    const std::int64_t tail = end_ns - last;
    if (tail > kTailSlackNs)
      c.telemetry_tail_lost = static_cast<double>((tail - kTailSlackNs) / kCycleNs);
  }
  return c;
}

}  // namespace zenith::bench
