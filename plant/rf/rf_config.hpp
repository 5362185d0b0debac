// Reads the `antenna:`, `beacon:` and `receiver:` sections of the plant's file (docs/plant.md),
// each key within its range of rf_param_tables.hpp. All keys are optional (absent = the default);
// `beacon.kind: track` needs `track:`, a list of [t_s, az_deg, el_deg] rows with t_s strictly
// increasing. Unknown or duplicate keys, wrong types and values out of range are errors that
// name the file, line and key:
//   plant.yaml:12: receiver.cn0_dbhz: expected a number in [0, 120], got "130"
// Throws config::ConfigError.
#pragma once

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <string_view>

#include "plant/rf/rf_params.hpp"
#include "tools/config/yaml_reader.hpp"

namespace zenith::plant::rf {

/// Whether `key` is one of the three sections.
bool is_rf_section(std::string_view key) noexcept;

/// Reads the section `key` (antenna, beacon or receiver) at `node` into `out`, for a reader of
/// the whole file that meets the key in its root mapping. A null node leaves the defaults.
void read_rf_section(const config::YamlReader& reader, std::string_view key, const YAML::Node& node,
                     const config::Loc& loc, RfConfig& out);

/// The sections of a document whose root mapping holds only them; nothing when none is there
/// (no receiver). `source_name` stands for the file in messages.
std::optional<RfConfig> parse_rf_string(const std::string& yaml_text,
                                        const std::string& source_name);

}  // namespace zenith::plant::rf
