// junit.xml of a bench run, for CI systems: one testcase per case, a failure per failed
// criterion, an error for a case that could not run.
#pragma once

#include <filesystem>
#include <vector>

#include "bench/run/case_run.hpp"

namespace zenith::bench {

void write_junit_xml(const std::filesystem::path& path, const std::vector<CaseOutcome>& cases);

}  // namespace zenith::bench
