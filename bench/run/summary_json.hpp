// summary.json of a bench run (issue 6 §5): {"cases": [{"name", "verdict", "metrics",
// "criteria"}]}.
#pragma once

#include <filesystem>
#include <vector>

#include "bench/cases/requirement_set.hpp"
#include "bench/run/case_run.hpp"

namespace zenith::bench {

/// Writes the summary; non-finite metrics (not computable in a case) are written as null.
/// With `requirements`, its rows go in too ("requirements": [{"id", "statement", "bound"}]), for
/// the report's traceability table.
void write_summary_json(const std::filesystem::path& path, const std::vector<CaseOutcome>& cases,
                        const RequirementSet* requirements = nullptr);

}  // namespace zenith::bench
