// A case's `tracking:` section (docs/test-cases.md, "Tracking"): the tracking mode the bench
// commands the controller into, when, and the scan period over which the bench averages the true
// boresight into the scan centre that the beacon metrics judge. A case with it runs the plant's
// tracking receiver and tells the controller to expect it (bench/app/process_configs.cpp).
#pragma once

#include "bench/cases/case_fields.hpp"
#include "bench/cases/test_case.hpp"

namespace zenith::bench {

/// Reads `tracking:` into tc.tracking when given, then check_tracking_needs (call it after the
/// plant and the criteria are read); errors name file, line and field.
void read_tracking(const config::YamlReader& reader, const case_yaml::Fields& case_fields,
                   TestCase& tc);

/// A case with `tracking:` or a criterion on a beacon metric (is_beacon_metric) needs the plant's
/// tracking receiver: one of the plant's `antenna:`, `beacon:`, `receiver:` sections.
void check_tracking_needs(const config::YamlReader& reader, const TestCase& tc);

/// The scan centre's period for a mode, when the case gives none: the controller's default scan
/// (docs/acu-config.md, `tracking:`): conical one circle (2 s), cross two axes out and back
/// (2 × 4 s); step and program track do not scan.
double default_centre_period_s(std::string_view mode) noexcept;

}  // namespace zenith::bench
