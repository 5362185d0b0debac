// Monte Carlo cases in a campaign. Each becomes its draws: one run of the case per draw, with its
// own plant seed (a new assembly within the profile's tolerances, new noise and wind) and its
// own folder, run like any other case. Their outcomes then fold back into one outcome, whose
// criteria bound a statistic across the draws (docs/test-cases.md, "Monte Carlo").
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bench/cases/test_case.hpp"
#include "bench/run/case_run.hpp"

namespace zenith::bench {

/// Where a run of an expanded campaign comes from: a case, and its draw (-1: not a Monte Carlo
/// case).
struct RunOrigin {
  std::size_t case_index = 0;
  int draw = -1;
};

struct ExpandedCampaign {
  std::vector<TestCase> runs;     ///< draws named "<case>/draw-NN", so their folder nests
  std::vector<RunOrigin> origin;  ///< parallel to runs
};

/// The plant seed of a draw: monte_carlo.seed + draw (so that any draw reruns as a plain case
/// with `plant: {seed: ...}`).
std::int64_t draw_seed(const MonteCarlo& mc, int draw) noexcept;

/// "draw-07": two digits at least, as many as the last draw's index needs.
std::string draw_folder(int draw, int draws);

/// Every case's runs; at most `max_draws` draws of each Monte Carlo case when given (a smoke
/// run). A draw's comparisons go to the same draw of the other case, which must then be a Monte
/// Carlo case with the same draws and seed (the same mounts); throws config::ConfigError
/// naming the criterion otherwise.
ExpandedCampaign expand_draws(const std::vector<TestCase>& cases,
                              std::optional<int> max_draws = std::nullopt);

/// The statistic of `values` across draws; NaN when empty or when any value is NaN (a draw
/// without the figure leaves the statistic undefined). p95 is by nearest rank, as the metrics'
/// quantiles are. kWorst is the maximum for a max bound and the minimum for a min bound.
double over_draws(OverDraws statistic, bool max_bound, std::vector<double> values);

/// The statistic's name as it is reported: "max", "p95", "mean" or "min".
const char* to_string(OverDraws statistic, bool max_bound) noexcept;

/// One Monte Carlo case's outcome from its draws' (in draw order). The verdict is an error when
/// a draw could not run, else pass when every statistic is within its bound.
CaseOutcome fold_draws(const TestCase& test_case, std::vector<CaseOutcome> draws);

/// The outcomes parallel to `cases` from those of `expanded.runs`.
std::vector<CaseOutcome> fold_campaign(const std::vector<TestCase>& cases,
                                       const ExpandedCampaign& expanded,
                                       std::vector<CaseOutcome> run_outcomes);

}  // namespace zenith::bench
