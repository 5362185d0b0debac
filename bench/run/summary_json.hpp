// summary.json of a bench run (issue 6 §5): {"cases": [{"name", "verdict", "metrics",
// "criteria"}]}.
#pragma once

#include <filesystem>
#include <vector>

#include "bench/run/case_run.hpp"

namespace zenith::bench {

/// Writes the summary; non-finite metrics (not computable in a case) are written as null.
void write_summary_json(const std::filesystem::path& path, const std::vector<CaseOutcome>& cases);

}  // namespace zenith::bench
