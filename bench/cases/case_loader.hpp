// Reading and validating zenith-bench test cases (docs/test-cases.md). Errors name the file, line
// and field: `case.yaml:7: trajectory.points[1].dwell_s: expected a number, got "abc"`.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "bench/cases/test_case.hpp"
#include "tools/config/yaml_reader.hpp"

namespace zenith::bench {

/// Reads and validates a case file (and its ephemeris CSV). Throws config::ConfigError.
TestCase load_case(const std::filesystem::path& path);

/// The case files named: files as given, directories as every *.yaml below them, sorted.
/// A missing path throws config::ConfigError naming it.
std::vector<std::filesystem::path> find_cases(const std::vector<std::string>& files_or_dirs);

}  // namespace zenith::bench
