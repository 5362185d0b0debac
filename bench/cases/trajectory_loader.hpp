// The trajectory: section of a case file (docs/test-cases.md, "Trajectories"). Private to
// zenith_bench_cases.
#pragma once

#include <filesystem>

#include "bench/cases/case_fields.hpp"

namespace zenith::bench::case_yaml {

/// Reads `t`, a mapping with a kind; an ephemeris file is relative to `dir`. Sets
/// `culmination_given` when a pass names its culmination_s.
Trajectory parse_trajectory(const YamlReader& r, const Entry& t, const std::filesystem::path& dir,
                            bool& culmination_given);

}  // namespace zenith::bench::case_yaml
