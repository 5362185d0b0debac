// The three sections' reader: a table's keys within their ranges, the beacon's kind and track.
#include "plant/rf/rf_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <span>
#include <type_traits>
#include <variant>
#include <vector>

#include "plant/rf/rf_param_tables.hpp"

namespace zenith::plant::rf {
namespace {

using config::Loc;
using config::YamlReader;

template <class S>
const params::Param<S>* find_param(std::span<const params::Param<S>> table, std::string_view key) {
  const auto it =
      std::find_if(table.begin(), table.end(), [&](const auto& p) { return p.key == key; });
  return it == table.end() ? nullptr : &*it;
}

// Reads one entry into s if `table` has its key; returns whether it had.
template <class S>
bool read_param(const YamlReader& r, const YamlReader::Entry& e,
                std::span<const params::Param<S>> table, S& s) {
  const params::Param<S>* p = find_param(table, e.key);
  if (p == nullptr) return false;
  std::visit(
      [&](auto m) {
        using V = std::remove_reference_t<decltype(s.*m)>;
        if constexpr (std::is_same_v<V, double>) {
          s.*m = r.number_within(e.value, e.loc, p->range.min, p->range.max);
        } else if constexpr (std::is_integral_v<V> && !std::is_same_v<V, bool>) {
          s.*m = static_cast<V>(r.integer(e.value, e.loc, static_cast<std::int64_t>(p->range.min),
                                          static_cast<std::int64_t>(p->range.max)));
        }
      },
      p->member);
  return true;
}

template <class S>
std::vector<std::string_view> keys_with(std::span<const params::Param<S>> table,
                                        std::initializer_list<std::string_view> extra) {
  std::vector<std::string_view> keys(extra);
  for (const auto& p : table) keys.push_back(p.key);
  return keys;
}

template <class S>
void read_table(const YamlReader& r, const YAML::Node& node, const Loc& loc,
                std::span<const params::Param<S>> table, S& s) {
  for (const auto& e : r.mapping(node, loc, keys_with(table, {}))) read_param(r, e, table, s);
}

std::vector<TrackPoint> read_track(const YamlReader& r, const YAML::Node& node, const Loc& loc) {
  const auto items = r.list(node, loc);
  if (items.size() < 2 || items.size() > params::kMaxTrackRows) {
    r.expected(node, loc, fmt::format("a list of 2..{} rows", params::kMaxTrackRows));
  }
  std::vector<TrackPoint> rows;
  rows.reserve(items.size());
  for (const auto& item : items) {
    const std::vector<double> v = r.numbers(item.value, item.loc, 3);
    const auto check = [&](double x, const params::Range& range, std::string_view what) {
      if (!range.contains(x)) {
        r.fail(item.loc,
               fmt::format("expected {} in {}..{}, got {}", what, range.min, range.max, x));
      }
    };
    check(v[0], params::kTrackTime, "t_s");
    check(v[1], params::kTrackAzimuth, "az_deg");
    check(v[2], params::kTrackElevation, "el_deg");
    if (!rows.empty() && !(v[0] > rows.back().t_s)) {
      r.fail(item.loc,
             fmt::format("expected t_s > {} (the row before), got {}", rows.back().t_s, v[0]));
    }
    rows.push_back({v[0], v[1], v[2]});
  }
  return rows;
}

void read_beacon(const YamlReader& r, const YAML::Node& node, const Loc& loc, BeaconParams& b) {
  const auto table = params::geo_beacon_params();
  std::optional<Loc> kind_loc;
  for (const auto& e : r.mapping(node, loc, keys_with(table, {"kind", "track"}))) {
    if (e.key == "kind") {
      b.kind = r.choice(e.value, e.loc, {"geostationary", "track"}) == "track"
                   ? BeaconKind::track
                   : BeaconKind::geostationary;
      kind_loc = e.loc;
    } else if (e.key == "track") {
      b.track = read_track(r, e.value, e.loc);
    } else {
      read_param(r, e, table, b.geostationary);
    }
  }
  if (b.kind == BeaconKind::track && b.track.empty()) {
    r.fail(kind_loc.value_or(loc), "kind track needs a track: table");
  }
}

}  // namespace

bool is_rf_section(std::string_view key) noexcept {
  return std::find(params::kRfSections.begin(), params::kRfSections.end(), key) !=
         params::kRfSections.end();
}

void read_rf_section(const YamlReader& reader, std::string_view key, const YAML::Node& node,
                     const Loc& loc, RfConfig& out) {
  if (key == "antenna") {
    read_table(reader, node, loc, params::antenna_params(), out.antenna);
  } else if (key == "beacon") {
    read_beacon(reader, node, loc, out.beacon);
  } else if (key == "receiver") {
    read_table(reader, node, loc, params::receiver_params(), out.receiver);
  } else {
    reader.fail(loc, fmt::format("not an RF section: {}", key));
  }
}

std::optional<RfConfig> parse_rf_string(const std::string& yaml_text,
                                        const std::string& source_name) {
  const YAML::Node root = config::load_yaml_text(yaml_text, source_name);
  const YamlReader reader(source_name);
  const Loc top{YamlReader::line_of(root, 1), ""};
  std::optional<RfConfig> config;
  for (const auto& e :
       reader.mapping(root, top, {params::kRfSections.begin(), params::kRfSections.end()})) {
    if (!config) config.emplace();
    read_rf_section(reader, e.key, e.value, e.loc, *config);
  }
  return config;
}

}  // namespace zenith::plant::rf
