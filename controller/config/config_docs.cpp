#include "controller/config/config_docs.hpp"

#include <fmt/format.h>

#include <array>
#include <stdexcept>
#include <vector>

#include "controller/config/acu_config.hpp"
#include "controller/config/acu_params.hpp"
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

// A flat section: every key directly under `name`.
std::string flat_example(std::string_view name, const std::vector<params::DocRow>& rows) {
  std::string out = fmt::format("{}:\n", name);
  for (const params::DocRow& row : rows)
    out += fmt::format("  {}: {}\n", row.key, row.default_text);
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

std::string supervision_example_yaml() {
  return flat_example("supervision", params::supervision_rows(default_acu_config().supervision));
}

std::string loop_example_yaml() {
  return flat_example("loop", params::loop_rows(default_acu_config().loop));
}

std::string control_example_yaml() {
  const AcuConfig defaults = default_acu_config();
  std::string out = fmt::format("control:\n  mode: {}\n", mode_name(defaults.loop.initial_mode));
  std::string group;  // the sub-mapping being written ("gains"), empty at the section's level
  for (const params::DocRow& row : params::control_rows(defaults.control)) {
    const std::size_t dot = row.key.find('.');
    const std::string row_group = dot == std::string::npos ? "" : row.key.substr(0, dot);
    if (row_group != group && !row_group.empty()) out += fmt::format("  {}:\n", row_group);
    group = row_group;
    const std::string key = group.empty() ? row.key : row.key.substr(dot + 1);
    out += fmt::format("{}{}: {}\n", group.empty() ? "  " : "    ", key, row.default_text);
  }
  return out;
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
constexpr std::array<Generated, 3> kGenerated{{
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
