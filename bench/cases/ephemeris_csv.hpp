// Ephemeris tables as a tracking program writes them: a CSV file with the header exactly
// `t_s,az_deg,el_deg`, t_s strictly increasing seconds from case start, az in [0, 360), el in
// [-90, 90]. Errors name the file and its line: `pass.csv:5: t_s: ...`.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "bench/cases/test_case.hpp"

namespace zenith::bench {

/// Parses CSV text; messages name `source_name`. Throws config::ConfigError.
std::vector<TablePoint> parse_ephemeris_csv(const std::string& text,
                                            const std::string& source_name);

/// Reads a CSV file. Throws config::ConfigError.
std::vector<TablePoint> load_ephemeris_csv(const std::filesystem::path& path);

/// The CSV text of a table (numbers written to round-trip exactly).
std::string format_ephemeris_csv(const std::vector<TablePoint>& points);

}  // namespace zenith::bench
