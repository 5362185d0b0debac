#include "controller/config/config_docs.hpp"

#include <fmt/format.h>

#include <array>
#include <stdexcept>
#include <vector>

#include "controller/config/acu_config.hpp"
#include "controller/config/acu_params.hpp"
#include "controller/config/canopen_params.hpp"
#include "controller/control/control_params.hpp"
#include "controller/tracking/tracking_params.hpp"
#include "tools/config/param_docs.hpp"

namespace zenith::ctl {
namespace {

std::string_view mode_name(ControlMode mode) {
  return mode == ControlMode::kJoint ? "joint" : "workspace";
}

using params::docs_table;
using params::markdown_begin;
using params::markdown_end;
using params::replace_between;
using params::yaml_begin;
using params::yaml_end;

// The rows of section `name` as a YAML block: "gains.kp" goes under "gains:". Rows without a
// default (a key that is only a heading in the docs) are left out.
std::string nested_example(std::string_view name, const std::vector<params::DocRow>& rows) {
  std::string out = fmt::format("{}:\n", name);
  std::vector<std::string> open;  // the sub-mappings being written, outermost first
  for (const params::DocRow& row : rows) {
    if (row.default_text.empty()) continue;
    std::vector<std::string> path;
    for (std::size_t from = 0;;) {
      const std::size_t dot = row.key.find('.', from);
      path.push_back(row.key.substr(from, dot - from));
      if (dot == std::string::npos) break;
      from = dot + 1;
    }
    std::size_t common = 0;
    while (common < open.size() && common + 1 < path.size() && open[common] == path[common]) {
      ++common;
    }
    open.resize(common);
    for (; open.size() + 1 < path.size(); open.push_back(path[open.size()])) {
      out += fmt::format("{:{}}{}:\n", "", 2 * (open.size() + 1), path[open.size()]);
    }
    out += fmt::format("{:{}}{}: {}\n", "", 2 * path.size(), path.back(), row.default_text);
  }
  return out;
}

}  // namespace

std::string control_docs_table() {
  const AcuConfig defaults = default_acu_config();
  std::vector<params::DocRow> rows = {{"mode", "`joint` \\| `workspace`",
                                       fmt::format("`{}`", mode_name(defaults.loop.initial_mode)),
                                       "the loop's initial mode"}};
  for (params::DocRow& row : params::control_rows(defaults.control)) rows.push_back(std::move(row));
  return docs_table(rows);
}

std::string tracking_docs_table() {
  const tracking::TrackingConfig defaults = default_acu_config().tracking;
  std::vector<params::DocRow> rows = {{"mode", "`program` \\| `conical` \\| `cross` \\| `step`",
                                       fmt::format("`{}`", tracking::to_string(defaults.mode)),
                                       "the tracking mode at start"}};
  for (params::DocRow& row : tracking::params::tracking_rows(defaults)) {
    rows.push_back(std::move(row));
  }
  return docs_table(rows);
}

std::string tracking_example_yaml() {
  const tracking::TrackingConfig defaults = default_acu_config().tracking;
  std::vector<params::DocRow> rows = {
      {"mode", "", std::string(tracking::to_string(defaults.mode)), ""}};
  for (params::DocRow& row : tracking::params::tracking_rows(defaults)) {
    rows.push_back(std::move(row));
  }
  return nested_example("tracking", rows);
}

std::string supervision_docs_table() {
  return docs_table(params::supervision_rows(default_acu_config().supervision));
}

std::string loop_docs_table() { return docs_table(params::loop_rows(default_acu_config().loop)); }

std::string canopen_docs_table() {
  return docs_table(params::canopen_rows(default_acu_config().canopen));
}

std::string canopen_example_yaml() {
  return nested_example("canopen", params::canopen_rows(default_acu_config().canopen));
}

std::string supervision_example_yaml() {
  return nested_example("supervision", params::supervision_rows(default_acu_config().supervision));
}

std::string loop_example_yaml() {
  return nested_example("loop", params::loop_rows(default_acu_config().loop));
}

std::string control_example_yaml() {
  const AcuConfig defaults = default_acu_config();
  std::vector<params::DocRow> rows = {
      {"mode", "", std::string(mode_name(defaults.loop.initial_mode)), ""}};
  for (params::DocRow& row : params::control_rows(defaults.control)) rows.push_back(std::move(row));
  return nested_example("control", rows);
}

namespace {

struct Generated {
  std::string_view name;
  std::string (*table)();
  std::string (*example)();
};
constexpr std::array<Generated, 5> kGenerated{{
    {"canopen", canopen_docs_table, canopen_example_yaml},
    {"control", control_docs_table, control_example_yaml},
    {"tracking", tracking_docs_table, tracking_example_yaml},
    {"supervision", supervision_docs_table, supervision_example_yaml},
    {"loop", loop_docs_table, loop_example_yaml},
}};

}  // namespace

std::string generated_docs(std::string_view docs_text) {
  std::string text(docs_text);
  for (const Generated& g : kGenerated) {
    text = replace_between(text, markdown_begin(g.name), markdown_end(g.name), g.table());
  }
  return text;
}

std::string generated_example(std::string_view example_text) {
  std::string text(example_text);
  for (const Generated& g : kGenerated) {
    text = replace_between(text, yaml_begin(g.name), yaml_end(g.name), g.example());
  }
  return text;
}

}  // namespace zenith::ctl
