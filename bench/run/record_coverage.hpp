// Whether a case's record covers the case: a verdict comes only from a complete run. The
// plant's truth is the bench's yardstick, so a hole in it is no verdict (an error); the
// controller's telemetry stopping while the controller was meant to run is lost telemetry
// (TEL-1), which judges the controller.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bench/run/case_metrics.hpp"

namespace zenith::bench {

/// Longer than this without a truth sample hides what the antenna did: no verdict.
inline constexpr std::int64_t kMaxTruthGapNs = 100'000'000;

struct RecordCoverage {
  double truth_lost = 0;        ///< truth samples missing: in gaps and after the last one
  double truth_gap_max_ms = 0;  ///< the longest stretch without a truth sample, the tail included
  /// Controller cycles without telemetry at the end of a case the controller was meant to
  /// run to the end of (its telemetry stopped, or never came).
  double telemetry_tail_lost = 0;
  std::vector<std::string> problems;  ///< why the truth does not cover the case (empty: it does)
};

/// `truth_period_ns`: the plant's truth period; `controller_up_at_end`: the controller was
/// meant to be running at the end (no crash of the case's fault timeline left it down).
RecordCoverage record_coverage(const Collected& data, std::int64_t end_ns,
                               std::int64_t truth_period_ns, bool controller_up_at_end);

}  // namespace zenith::bench
