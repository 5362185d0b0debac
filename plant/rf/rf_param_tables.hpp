// The keys of the `antenna:`, `beacon:` and `receiver:` sections (rf_params.hpp), declared once:
// key, unit, range, meaning and field (tools/config/param_table.hpp). The reader (rf_config.hpp)
// takes its ranges from here and docs/plant.md's tables of the three sections are generated from
// here (zenith-plant-config-docs). The beacon's kind and track table are declared beside them.
#pragma once

#include <array>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "plant/rf/rf_params.hpp"
#include "tools/config/param_table.hpp"

namespace zenith::plant::rf::params {

using namespace config::params;  // the table mechanism

std::span<const Param<AntennaParams>> antenna_params();
/// beacon: but kind and track.
std::span<const Param<GeoBeaconParams>> geo_beacon_params();
std::span<const Param<ReceiverParams>> receiver_params();

/// The columns of a track row [t_s, az_deg, el_deg] and the table's size.
inline constexpr Range kTrackTime = Range::at_least(0.0, 1e7);
inline constexpr Range kTrackAzimuth = Range::at_least(-360.0, 360.0);
inline constexpr Range kTrackElevation = Range::at_least(-90.0, 90.0);
inline constexpr std::size_t kMaxTrackRows = 100'000;

/// The sections, in docs/plant.md's order.
inline constexpr std::array<std::string_view, 3> kRfSections = {"antenna", "beacon", "receiver"};

/// The rows of docs/plant.md's table of `section` with the values of `c`; throws
/// std::invalid_argument for another name.
std::vector<DocRow> rf_rows(std::string_view section, const RfConfig& c);

/// The page with the three sections' generated tables as the tables give them (markers
/// "plant antenna", "plant beacon", "plant receiver").
std::string generated_rf_docs(std::string_view docs_text);

}  // namespace zenith::plant::rf::params
