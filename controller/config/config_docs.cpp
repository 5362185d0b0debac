#include "controller/config/config_docs.hpp"

#include <fmt/format.h>

#include <array>
#include <stdexcept>
#include <vector>

#include "controller/config/acu_config.hpp"
#include "controller/config/acu_params.hpp"
#include "controller/config/canopen_params.hpp"
#include "controller/control/control_params.hpp"

namespace zenith::ctl {
namespace {

std::string_view mode_name(ControlMode mode) {
  return mode == ControlMode::kJoint ? "joint" : "workspace";
}

constexpr std::string_view kHeader =
    "| key | unit / range | default | meaning |\n|---|---|---|---|\n";

std::string table_rows(const std::vector<params::DocRow>& rows) {
  std::string out;
  for (const params::DocRow& row : rows) {
    out += fmt::format("| `{}` | {} | {} | {} |\n", row.key, row.unit_range, row.default_text,
                       row.meaning);
  }
  return out;
}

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
  std::string out(kHeader);
  out += fmt::format("| `mode` | `joint` \\| `workspace` | `{}` | the loop's initial mode |\n",
                     mode_name(defaults.loop.initial_mode));
  return out + table_rows(params::control_rows(defaults.control));
}

std::string supervision_docs_table() {
  return std::string(kHeader) +
         table_rows(params::supervision_rows(default_acu_config().supervision));
}

std::string loop_docs_table() {
  return std::string(kHeader) + table_rows(params::loop_rows(default_acu_config().loop));
}

std::string canopen_docs_table() {
  return std::string(kHeader) + table_rows(params::canopen_rows(default_acu_config().canopen));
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

std::string replace_between(std::string_view text, std::string_view begin, std::string_view end,
                            std::string_view content) {
  const auto line_at = [&](std::string_view marker, std::size_t from) {
    std::size_t at = from;
    while ((at = text.find(marker, at)) != std::string_view::npos) {
      const bool starts = at == 0 || text[at - 1] == '\n';
      const std::size_t after = at + marker.size();
      if (starts && (after == text.size() || text[after] == '\n')) return at;
      at = after;
    }
    throw std::runtime_error(fmt::format("no line {:?}", marker));
  };
  const std::size_t b = line_at(begin, 0) + begin.size() + 1;
  const std::size_t e = line_at(end, b);
  return fmt::format("{}{}{}", text.substr(0, b), content, text.substr(e));
}

std::string markdown_begin(std::string_view name) {
  return fmt::format("<!-- generated from the parameter tables: {} -->", name);
}
std::string markdown_end(std::string_view name) {
  return fmt::format("<!-- end of the generated {} -->", name);
}
std::string yaml_begin(std::string_view name) {
  return fmt::format("# generated from the parameter tables: {}", name);
}
std::string yaml_end(std::string_view name) {
  return fmt::format("# end of the generated {}", name);
}

namespace {

struct Generated {
  std::string_view name;
  std::string (*table)();
  std::string (*example)();
};
constexpr std::array<Generated, 4> kGenerated{{
    {"canopen", canopen_docs_table, canopen_example_yaml},
    {"control", control_docs_table, control_example_yaml},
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
