// Reading and validating zenith-bench test cases (docs/test-cases.md). Errors name the file, line
// and field: `case.yaml:7: trajectory.points[1].dwell_s: expected a number, got "abc"`.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "bench/cases/requirement_set.hpp"
#include "bench/cases/test_case.hpp"
#include "tools/config/yaml_reader.hpp"

namespace zenith::bench {

/// Reads and validates a case file (and its ephemeris CSV). Throws config::ConfigError.
TestCase load_case(const std::filesystem::path& path);

/// Each criterion's `req` against the requirements: an unknown ID is an error
/// ("case.yaml:31: criterion on sync_jitter_p99_us: req TIM-9 is not in docs/requirements.md"),
/// and with `every` a criterion without one too. Empty when all is well.
std::vector<std::string> check_requirements(const TestCase& test_case,
                                            const RequirementSet& requirements, bool every);

/// The case files named: files as given, directories as every *.yaml below them, sorted.
/// A missing path throws config::ConfigError naming it.
std::vector<std::filesystem::path> find_cases(const std::vector<std::string>& files_or_dirs);

}  // namespace zenith::bench
