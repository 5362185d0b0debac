#include "bench/app/process_configs.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "controller/config/acu_config.hpp"
#include "plant/app/plant_setup.hpp"
#include "tools/config/yaml_reader.hpp"

namespace zenith::bench {
namespace {

std::string emit(const YAML::Node& node) {
  YAML::Emitter out;
  out << node;
  return std::string(out.c_str()) + "\n";
}

}  // namespace

std::string plant_config_yaml(const TestCase& c) {
  YAML::Node root =
      c.plant.node.IsMap() ? YAML::Clone(c.plant.node) : YAML::Node(YAML::NodeType::Map);
  // The case's `plant.seed` is the plant's physics.seed.
  if (root["seed"]) {
    root["physics"]["seed"] = root["seed"];
    root.remove("seed");
  }
  // The bench applies bus and controller faults itself.
  YAML::Node faults(YAML::NodeType::Sequence);
  for (const Fault& f : c.faults) {
    if (f.site == FaultSite::kPlant) faults.push_back(YAML::Clone(f.node.node));
  }
  if (faults.size() > 0) root["faults"] = faults;
  return emit(root);
}

std::string controller_config_yaml(const TestCase& c) {
  if (!c.controller_config.node.IsMap()) return {};
  return emit(c.controller_config.node);
}

namespace {

// The processes' readers name their own source and line; the bench reports the case file, the
// section's line and the field path within the section ("case.yaml:6: plant.loads.wind...").
constexpr const char* kMarker = "@section@";

[[noreturn]] void rethrow(const std::exception& e, const std::string& where, int line,
                          const char* section) {
  std::string message = e.what();
  const std::string prefix = std::string(kMarker) + ":";
  if (message.rfind(prefix, 0) == 0) {
    const std::size_t field = message.find(": ", prefix.size());
    message = field == std::string::npos ? message.substr(prefix.size())
                                         : std::string(section) + "." + message.substr(field + 2);
  }
  throw config::ConfigError(fmt::format("{}:{}: {}", where, line, message));
}

}  // namespace

void check_process_configs(const TestCase& c) {
  const std::string where = c.source.string();
  try {
    (void)plant::parse_plant_setup_string(plant_config_yaml(c), kMarker);
  } catch (const std::exception& e) {
    rethrow(e, where, c.plant.line, "plant");
  }
  const std::string acu = controller_config_yaml(c);
  if (acu.empty()) return;
  try {
    (void)ctl::parse_acu_config_string(acu, kMarker);
  } catch (const std::exception& e) {
    rethrow(e, where, c.controller_config.line, "controller.config");
  }
}

}  // namespace zenith::bench
