#include "plant/core/plant_setup.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "plant/faults/fault_file.hpp"
#include "plant/physics/plant_config.hpp"
#include "tools/config/yaml_reader.hpp"

namespace zenith::plant {
namespace {

using config::Loc;
using config::YamlReader;

can::NodeMap parse_nodes(const YamlReader& r, const YAML::Node& node, const Loc& loc) {
  can::NodeMap nodes = can::kDefaultNodeMap;
  for (const auto& e : r.mapping(node, loc, {"drives", "encoders"})) {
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

CanopenSettings parse_canopen(const YamlReader& r, const YAML::Node& node, const Loc& loc) {
  CanopenSettings s;
  for (const auto& e : r.mapping(node, loc,
                                 {"heartbeat_ms", "drive_pu_per_rev", "rpdo_timeout_ms",
                                  "following_error_window_pu", "following_error_timeout_ms",
                                  "encoder_transmission_type", "encoder_cyclic_timer_ms"})) {
    const auto u16 = [&] {
      return static_cast<std::uint16_t>(r.integer(e.value, e.loc, 0, 65535));
    };
    if (e.key == "heartbeat_ms") {
      s.heartbeat_ms = u16();
    } else if (e.key == "drive_pu_per_rev") {
      s.drive_pu_per_rev = static_cast<std::uint32_t>(r.integer(e.value, e.loc, 1, 1 << 30));
    } else if (e.key == "rpdo_timeout_ms") {
      s.rpdo_timeout_ms = u16();
    } else if (e.key == "following_error_window_pu") {
      s.following_error_window_pu =
          static_cast<std::uint32_t>(r.integer(e.value, e.loc, 0, 0xFFFFFFFFLL));
    } else if (e.key == "following_error_timeout_ms") {
      s.following_error_timeout_ms = u16();
    } else if (e.key == "encoder_transmission_type") {
      const auto t = r.integer(e.value, e.loc, 1, 255);
      if (t > 240 && t < 254) {
        r.expected(e.value, e.loc, "1..240 (every n SYNCs) or 254/255 (cyclic on 0x6200)");
      }
      s.encoder_transmission_type = static_cast<std::uint8_t>(t);
    } else {
      s.encoder_cyclic_timer_ms = u16();
    }
  }
  return s;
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
  setup.params = parse_plant_model_node(root, source_name,
                                        {"geometry", "nodes", "canopen", "truth", "faults"});
  if (!root.IsMap()) return setup;
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string key = it->first.Scalar();
    const Loc loc{YamlReader::line_of(it->second.IsNull() ? it->first : it->second, 1), key};
    if (key == "geometry") {
      setup.geometry = parse_geometry_node(it->second, source_name, "geometry");
    } else if (key == "nodes") {
      setup.nodes = parse_nodes(r, it->second, loc);
    } else if (key == "canopen") {
      setup.canopen = parse_canopen(r, it->second, loc);
    } else if (key == "truth") {
      for (const auto& e : r.mapping(it->second, loc, {"rate_hz"})) {
        setup.truth_rate_hz = r.number_in(e.value, e.loc, 1.0, 1000.0);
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
    } else if (key == "faults") {
      setup.faults = parse_faults_node(r, it->second, loc);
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
