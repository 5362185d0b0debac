// The parameters of the `tracking:` section (TrackingConfig), one line per key. validate()
// checks their ranges; a config reader and the docs table are generated from this table.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "controller/tracking/tracking_config.hpp"
#include "tools/config/param_table.hpp"

namespace zenith::ctl::tracking::params {

using namespace config::params;  // the table mechanism

/// Every numeric key of tracking: (mode is a name, see parse_tracking_mode).
std::span<const Param<TrackingConfig>> tracking_params();

/// The problem of the first out-of-range parameter, as "tracking.<key>: expected ...", or empty.
std::string check_tracking_ranges(const TrackingConfig& c);
/// The docs rows of the numeric keys, with `c`'s values as defaults.
std::vector<DocRow> tracking_rows(const TrackingConfig& c);

}  // namespace zenith::ctl::tracking::params
