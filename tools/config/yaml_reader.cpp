#include "tools/config/yaml_reader.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace zenith::config {

Loc Loc::child(std::string_view key, int child_line) const {
  return {child_line > 0 ? child_line : line,
          path.empty() ? std::string(key) : fmt::format("{}.{}", path, key)};
}

Loc Loc::index(std::size_t i, int child_line) const {
  return {child_line > 0 ? child_line : line, fmt::format("{}[{}]", path, i)};
}

void YamlReader::fail(const Loc& loc, std::string_view what) const {
  const std::string_view where = loc.path.empty() ? "<root>" : std::string_view(loc.path);
  if (loc.line > 0) {
    throw ConfigError(fmt::format("{}:{}: {}: {}", source_, loc.line, where, what));
  }
  throw ConfigError(fmt::format("{}: {}: {}", source_, where, what));
}

void YamlReader::expected(const YAML::Node& node, const Loc& loc, std::string_view what) const {
  fail(loc, fmt::format("expected {}, got {}", what, describe(node)));
}

int YamlReader::line_of(const YAML::Node& node, int fallback_line) {
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? fallback_line : mark.line + 1;
}

std::string YamlReader::describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "nothing (null)";
    case YAML::NodeType::Scalar:
      return node.Tag() == "!" ? fmt::format("{:?} (a quoted string)", node.Scalar())
                               : fmt::format("{:?}", node.Scalar());
    case YAML::NodeType::Sequence:
      return fmt::format("a list of {} item{}", node.size(), node.size() == 1 ? "" : "s");
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

std::optional<double> YamlReader::parse_number(const YAML::Node& node) {
  if (!node.IsScalar() || node.Tag() == "!") return std::nullopt;
  std::string_view text = node.Scalar();
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return value;
}

double YamlReader::number(const YAML::Node& node, const Loc& loc) const {
  const std::optional<double> value = parse_number(node);
  if (!value) expected(node, loc, "a number");
  if (!std::isfinite(*value)) expected(node, loc, "a finite number");
  return *value;
}

double YamlReader::number_in(const YAML::Node& node, const Loc& loc, double min, double max) const {
  const double v = number(node, loc);
  if (v < min || v > max) expected(node, loc, fmt::format("a number in [{}, {}]", min, max));
  return v;
}

double YamlReader::number_within(const YAML::Node& node, const Loc& loc, double min,
                                 double max) const {
  const std::optional<double> v = parse_number(node);
  if (!v || !std::isfinite(*v) || *v < min || *v > max) {
    expected(node, loc, fmt::format("a number in [{}, {}]", min, max));
  }
  return *v;
}

std::optional<YamlReader::SignedMagnitude> YamlReader::parse_integer(const YAML::Node& node) {
  if (!node.IsScalar() || node.Tag() == "!") return std::nullopt;
  std::string_view text = node.Scalar();
  SignedMagnitude out;
  if (!text.empty() && (text.front() == '-' || text.front() == '+')) {
    out.negative = text.front() == '-';
    text.remove_prefix(1);
  }
  int base = 10;
  if (text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X')) {
    base = 16;
    text.remove_prefix(2);
  }
  const auto [end, ec] =
      std::from_chars(text.data(), text.data() + text.size(), out.magnitude, base);
  if (text.empty() || ec != std::errc{} || end != text.data() + text.size()) return std::nullopt;
  return out;
}

std::int64_t YamlReader::integer(const YAML::Node& node, const Loc& loc, std::int64_t min,
                                 std::int64_t max) const {
  const std::string what = fmt::format("an integer in [{}, {}]", min, max);
  const std::optional<SignedMagnitude> m = parse_integer(node);
  if (!m || m->magnitude > static_cast<std::uint64_t>(INT64_MAX)) expected(node, loc, what);
  const std::int64_t v = m->negative ? -static_cast<std::int64_t>(m->magnitude)
                                     : static_cast<std::int64_t>(m->magnitude);
  if (v < min || v > max) expected(node, loc, what);
  return v;
}

std::uint64_t YamlReader::unsigned_integer(const YAML::Node& node, const Loc& loc,
                                           std::uint64_t min, std::uint64_t max) const {
  const std::optional<SignedMagnitude> m = parse_integer(node);
  if (!m || (m->negative && m->magnitude != 0) || m->magnitude < min || m->magnitude > max) {
    expected(node, loc, fmt::format("an integer in [{}, {}]", min, max));
  }
  return m->magnitude;
}

bool YamlReader::boolean(const YAML::Node& node, const Loc& loc) const {
  if (node.IsScalar() && node.Tag() != "!") {
    if (node.Scalar() == "true") return true;
    if (node.Scalar() == "false") return false;
  }
  expected(node, loc, "true or false");
}

std::string YamlReader::string(const YAML::Node& node, const Loc& loc) const {
  if (!node.IsScalar()) expected(node, loc, "a string");
  return node.Scalar();
}

std::string YamlReader::choice(const YAML::Node& node, const Loc& loc,
                               std::initializer_list<std::string_view> choices) const {
  std::string list;
  for (const auto c : choices) list += fmt::format("{}{}", list.empty() ? "" : ", ", c);
  if (node.IsScalar()) {
    for (const auto c : choices) {
      if (node.Scalar() == c) return node.Scalar();
    }
  }
  expected(node, loc, fmt::format("one of {}", list));
}

std::vector<double> YamlReader::numbers(const YAML::Node& node, const Loc& loc,
                                        std::size_t count) const {
  if (!node.IsSequence() || node.size() != count) {
    expected(node, loc, fmt::format("a list of {} numbers", count));
  }
  std::vector<double> v;
  for (std::size_t k = 0; k < count; ++k) {
    const YAML::Node item = node[k];
    v.push_back(number(item, loc.index(k, line_of(item, loc.line))));
  }
  return v;
}

std::vector<YamlReader::Entry> YamlReader::mapping(
    const YAML::Node& node, const Loc& loc, const std::vector<std::string_view>& allowed) const {
  std::vector<Entry> entries;
  if (node.IsNull()) return entries;
  if (!node.IsMap()) expected(node, loc, "a mapping");
  for (auto it = node.begin(); it != node.end(); ++it) {
    const YAML::Node key = it->first;
    const int key_line = line_of(key, loc.line);
    if (!key.IsScalar()) {
      fail({key_line, loc.path}, fmt::format("expected a field name, got {}", describe(key)));
    }
    const std::string name = key.Scalar();
    const Loc key_loc = loc.child(name, key_line);
    bool known = false;
    for (const auto a : allowed) known = known || a == name;
    if (!known) {
      std::string names;
      for (const auto a : allowed) names += fmt::format("{}{}", names.empty() ? "" : ", ", a);
      fail(key_loc, fmt::format("unknown key (expected one of: {})", names));
    }
    for (const Entry& e : entries) {
      if (e.key == name) {
        fail(key_loc, fmt::format("duplicate key (first given on line {})", e.loc.line));
      }
    }
    // A null value's mark points past the key (often to the next line): report the key's line.
    const int value_line = it->second.IsNull() ? key_line : line_of(it->second, key_line);
    entries.push_back({name, it->second, {value_line, key_loc.path}, key_line});
  }
  return entries;
}

std::vector<YamlReader::Entry> YamlReader::list(const YAML::Node& node, const Loc& loc) const {
  std::vector<Entry> items;
  if (node.IsNull()) return items;
  if (!node.IsSequence()) expected(node, loc, "a list");
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node item = node[i];
    items.push_back({std::string(), item, loc.index(i, line_of(item, loc.line)), 0});
  }
  return items;
}

YAML::Node load_yaml_text(const std::string& text, const std::string& source_name) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& ex) {
    const int line = ex.mark.is_null() ? 0 : ex.mark.line + 1;
    if (line > 0) {
      throw ConfigError(fmt::format("{}:{}: YAML syntax error: {}", source_name, line, ex.msg));
    }
    throw ConfigError(fmt::format("{}: YAML syntax error: {}", source_name, ex.msg));
  }
}

YAML::Node load_yaml_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(fmt::format("{}: cannot open the file", path.string()));
  std::stringstream text;
  text << in.rdbuf();
  return load_yaml_text(text.str(), path.string());
}

}  // namespace zenith::config
