// Comparison criteria: a case's metric against the same metric of another case of
// the same campaign, as a ratio with a bound — the patent's claim is workspace mode at least 5×
// better than joint mode on the same pass.
#pragma once

#include <vector>

#include "bench/cases/test_case.hpp"
#include "bench/run/case_run.hpp"

namespace zenith::bench {

/// The windows each case's metrics are needed over by the comparisons of all cases (its own
/// and others' against it), for RunOptions::extra_windows; parallel to `cases`.
std::vector<std::vector<Window>> comparison_windows(const std::vector<TestCase>& cases);

/// Names of the cases `cases` compare against that are not among them.
std::vector<std::string> missing_references(const std::vector<TestCase>& cases);

/// Adds each case's comparison results to its criteria and updates its verdict (a failed or
/// unavailable comparison fails a case that passed otherwise). `outcomes` parallel to `cases`.
void apply_comparisons(const std::vector<TestCase>& cases, std::vector<CaseOutcome>& outcomes);

}  // namespace zenith::bench
