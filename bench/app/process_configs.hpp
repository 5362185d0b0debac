// What the bench hands to the processes of a case: the plant's configuration file (the case's
// `plant` section with its `faults` merged in) and the controller's (`controller.config`), as
// YAML text, and their validation by the processes' own parsers before anything starts.
#pragma once

#include <string>

#include "bench/cases/test_case.hpp"

namespace zenith::bench {

/// The zenith-plant configuration of a case (its `plant` section and `faults`).
std::string plant_config_yaml(const TestCase& test_case);
/// The zenith-acu configuration of a case (`controller.config`, empty when absent).
std::string controller_config_yaml(const TestCase& test_case);

/// Parses both with zenith-plant's and zenith-acu's own readers; throws config::ConfigError (or
/// the readers' errors) prefixed with the case file and the section.
void check_process_configs(const TestCase& test_case);

}  // namespace zenith::bench
