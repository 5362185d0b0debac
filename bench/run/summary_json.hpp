// summary.json of a bench run: {"complete", "cases": [{"name", "verdict", "metrics",
// "criteria", ...}], "cases_not_run", "requirements"}. Written as each case finishes, so that a
// bench that is killed leaves the finished cases' results and says it was cut short.
#pragma once

#include <filesystem>
#include <vector>

#include "bench/cases/requirement_set.hpp"
#include "bench/run/case_run.hpp"

namespace zenith::bench {

/// How far the campaign got: "complete" is true only in the summary written after every case
/// ran; "interrupted" when SIGINT or SIGTERM cut it short; "cases_not_run" names the cases
/// still to run (or not run because of the interruption).
struct CampaignProgress {
  bool complete = true;
  bool interrupted = false;
  std::vector<std::string> not_run;
};

/// Writes the summary atomically (throws WriteError); non-finite metrics (not computable in a
/// case) are written as null. With `requirements`, its rows go in too ("requirements": [{"id",
/// "statement", "bound"}]), for the report's traceability table.
void write_summary_json(const std::filesystem::path& path, const std::vector<CaseOutcome>& cases,
                        const RequirementSet* requirements = nullptr,
                        const CampaignProgress& progress = {});

/// One case's own result (its summary entry alone: {"name", "verdict", ...}), atomically.
void write_case_result_json(const std::filesystem::path& path, const CaseOutcome& outcome);

}  // namespace zenith::bench
