// The verdict of a case that ran to its end: each of its criteria against its bound, over its
// window; the criteria every case is judged on whether it states them (no command refused, no
// telemetry lost); the console's pointing figures; and why the run judges nothing when it does
// not (the record does not cover a criterion, the declared load did not run).
#pragma once

#include <string>
#include <vector>

#include "bench/cases/test_case.hpp"
#include "bench/oracle/target_oracle.hpp"
#include "bench/run/case_metrics.hpp"
#include "bench/run/case_run.hpp"

namespace zenith::bench {

/// Judges `outcome` on its metrics (`outcome.metrics`, the whole case's) and, for a criterion
/// with a window, on the metrics over it: fills `criteria`, the pointing figures and `verdict`.
/// `unjudged`: why the record does not cover the case (record_coverage.hpp); any such reason,
/// or one found here, makes the verdict an error naming them all.
void judge_case(const TestCase& test_case, const Collected& data, const PlantFacts& plant,
                const TargetOracle& target, std::vector<std::string> unjudged,
                CaseOutcome& outcome);

}  // namespace zenith::bench
