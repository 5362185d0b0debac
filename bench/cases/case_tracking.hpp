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

/// Whether the case's plant runs the tracking receiver (any of its RF sections).
bool plant_has_receiver(const TestCase& tc);

}  // namespace zenith::bench
