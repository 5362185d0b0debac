// The record: section of a case file (docs/test-cases.md, "record"). Private to
// zenith_bench_cases.
#pragma once

#include "bench/cases/case_fields.hpp"
#include "bench/cases/case_record.hpp"

namespace zenith::bench::case_yaml {

/// Reads `e`, a mapping {every_s, bus_log}; errors name file, line and field.
CaseRecord parse_record(const YamlReader& r, const Entry& e);

/// Refuses a criterion (at `at`) on a metric the case's record cannot give
/// (record_loss_reason), naming the record's line.
void check_recorded(const YamlReader& r, const Loc& at, const std::string& metric,
                    const CaseRecord& record);

}  // namespace zenith::bench::case_yaml
