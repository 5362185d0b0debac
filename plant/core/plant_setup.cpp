#include "plant/core/plant_setup.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "plant/core/setup_param_tables.hpp"
#include "plant/faults/fault_file.hpp"
#include "plant/physics/plant_config.hpp"
#include "plant/rf/rf_config.hpp"
#include "tools/config/yaml_reader.hpp"

namespace zenith::plant {
namespace {

using config::Loc;
using config::YamlReader;

can::NodeMap parse_nodes(const YamlReader& r, const YAML::Node& node, const Loc& loc) {
  can::NodeMap nodes = can::kDefaultNodeMap;
  for (const auto& e : r.mapping(node, loc, {"drives", "encoders", "receiver"})) {
    if (e.key == "receiver") {
      nodes.receiver_node = static_cast<std::uint8_t>(r.integer(e.value, e.loc, 1, 127));
      continue;
    }
    auto& ids = e.key == "drives" ? nodes.drive_nodes : nodes.encoder_nodes;
    const auto items = r.list(e.value, e.loc);
    if (items.size() != ids.size()) r.expected(e.value, e.loc, "a list of 3 node ids");
    for (std::size_t i = 0; i < ids.size(); ++i) {
      ids[i] = static_cast<std::uint8_t>(r.integer(items[i].value, items[i].loc, 1, 127));
    }
  }
  if (const std::string problem = can::validate(nodes); !problem.empty()) {
    r.fail(loc, problem);
  }
  return nodes;
}

// The keys of `table` in the file's order, for the reader's check of unknown keys.
template <class S>
std::vector<std::string_view> keys_of(std::span<const params::Param<S>> table) {
  std::vector<std::string_view> keys;
  for (const auto& p : table) keys.push_back(p.key);
  return keys;
}

// Reads a mapping of whole numbers into `s`, each within its range of `table`.
template <class S>
void read_integers(const YamlReader& r, const YAML::Node& node, const Loc& loc,
                   std::span<const params::Param<S>> table, S& s) {
  for (const auto& e : r.mapping(node, loc, keys_of(table))) {
    const auto& p =
        *std::find_if(table.begin(), table.end(), [&](const auto& q) { return q.key == e.key; });
    const std::int64_t v = r.integer(e.value, e.loc, static_cast<std::int64_t>(p.range.min),
                                     static_cast<std::int64_t>(p.range.max));
    if (p.range.in_gap(static_cast<double>(v))) r.expected(e.value, e.loc, p.range.gap_text);
    std::visit([&](auto m) { s.*m = static_cast<std::remove_reference_t<decltype(s.*m)>>(v); },
               p.member);
  }
}

void read_truth(const YamlReader& r, const YAML::Node& node, const Loc& loc, PlantSetup& setup) {
  const auto& rate = params::truth_params().front();
  for (const auto& e : r.mapping(node, loc, keys_of(params::truth_params()))) {
    setup.truth_rate_hz = r.number_in(e.value, e.loc, rate.range.min, rate.range.max);
    // Truth is sampled at physics steps: the period must be a whole number of them.
    const double period_ns = 1e9 / setup.truth_rate_hz;
    const auto step_ns = static_cast<double>(setup.params.physics.step_ns);
    const double steps = period_ns / step_ns;
    if (std::abs(steps - std::round(steps)) > 1e-9 * steps || steps < 1.0) {
      r.fail(e.loc, fmt::format("the truth period ({} ns) must be a whole number of physics "
                                "steps ({} ns)",
                                period_ns, step_ns));
    }
  }
}

}  // namespace

PlantSetup default_plant_setup() { return PlantSetup{}; }

PlantSetup parse_plant_setup_string(const std::string& yaml_text, const std::string& source_name) {
  const YAML::Node root = config::load_yaml_text(yaml_text, source_name);
  const YamlReader r(source_name);
  if (!root.IsNull() && !root.IsMap()) r.expected(root, {1, "<root>"}, "a mapping");
  PlantSetup setup;
  setup.source = source_name;
  // The plant-model keys are read by their own parser, which rejects anything else but ours.
  setup.params = parse_plant_model_node(
      root, source_name,
      {"geometry", "nodes", "canopen", "truth", "faults", "antenna", "beacon", "receiver"});
  if (!root.IsMap()) return setup;
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string key = it->first.Scalar();
    const Loc loc{YamlReader::line_of(it->second.IsNull() ? it->first : it->second, 1), key};
    if (key == "geometry") {
      setup.geometry = parse_geometry_node(it->second, source_name, "geometry");
    } else if (key == "nodes") {
      setup.nodes = parse_nodes(r, it->second, loc);
    } else if (key == "canopen") {
      read_integers(r, it->second, loc, params::canopen_params(), setup.canopen);
    } else if (key == "truth") {
      read_truth(r, it->second, loc, setup);
    } else if (key == "faults") {
      setup.faults = parse_faults_node(r, it->second, loc);
    } else if (rf::is_rf_section(key)) {
      if (!setup.rf) setup.rf.emplace();
      rf::read_rf_section(r, key, it->second, loc, *setup.rf);
    }
  }
  // After the loop: the RF sections may come after the faults.
  for (std::size_t i = 0; i < setup.faults.size(); ++i) {
    const FaultSpec& f = setup.faults[i];
    if (f.target.type == TargetType::kReceiver && !setup.rf) {
      r.fail({f.source_line, fmt::format("faults[{}].target", i)},
             fmt::format("a {} fault needs the receiver: give antenna:, beacon: or receiver:",
                         to_string(f.kind)));
    }
  }
  return setup;
}

PlantSetup load_plant_setup(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw config::ConfigError(fmt::format("{}: cannot open the file", path.string()));
  std::stringstream text;
  text << in.rdbuf();
  return parse_plant_setup_string(text.str(), path.string());
}

}  // namespace zenith::plant
