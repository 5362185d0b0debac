// A case's `calibration: run` (docs/test-cases.md): the bench calibrates the plant draw first
// (bench/run/plant_calibration.hpp) and gives the controller the result.
#pragma once

#include "bench/cases/case_fields.hpp"
#include "bench/cases/test_case.hpp"

namespace zenith::bench {

/// Reads `calibration:` into tc.calibration_run_line when given (call it after `controller:`):
/// `run` only, and not beside a calibration file in controller.config.
void read_calibration(const config::YamlReader& reader, const case_yaml::Fields& case_fields,
                      TestCase& tc);

}  // namespace zenith::bench
