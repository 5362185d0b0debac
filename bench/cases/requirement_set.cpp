#include "bench/cases/requirement_set.hpp"

#include <fmt/format.h>

#include <cctype>
#include <map>
#include <sstream>

#include "bench/cases/case_bounds.hpp"
#include "bench/cases/input_file.hpp"
#include "tools/config/yaml_reader.hpp"

namespace zenith::bench {
namespace {

std::string trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return std::string(s.substr(b, e - b));
}

// The cells of a table row "| a | b |" (escaped pipes "\|" stay in their cell).
std::vector<std::string> cells(std::string_view row) {
  std::vector<std::string> out;
  std::string cell;
  bool open = false;
  for (std::size_t i = 0; i < row.size(); ++i) {
    const char c = row[i];
    if (c == '\\' && i + 1 < row.size() && row[i + 1] == '|') {
      cell += '|';
      ++i;
    } else if (c == '|') {
      if (open) out.push_back(trim(cell));
      cell.clear();
      open = true;
    } else {
      cell += c;
    }
  }
  return out;
}

}  // namespace

const Requirement* RequirementSet::find(std::string_view id) const noexcept {
  for (const Requirement& r : requirements_) {
    if (r.id == id) return &r;
  }
  return nullptr;
}

bool is_requirement_id(std::string_view text) noexcept {
  const std::size_t dash = text.find('-');
  if (dash < 2 || dash > 4 || dash == std::string_view::npos || dash + 1 >= text.size()) {
    return false;
  }
  for (std::size_t i = 0; i < dash; ++i) {
    if (!std::isupper(static_cast<unsigned char>(text[i]))) return false;
  }
  for (std::size_t i = dash + 1; i < text.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(text[i]))) return false;
  }
  return true;
}

RequirementSet parse_requirements(std::string_view markdown, const std::string& source) {
  std::vector<Requirement> out;
  std::map<std::string, int> seen;
  std::istringstream in{std::string(markdown)};
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string row = trim(line);
    if (row.empty() || row[0] != '|') continue;
    const std::vector<std::string> c = cells(row);
    if (c.empty() || !is_requirement_id(c[0])) continue;
    if (c.size() < 4) {
      throw RequirementError(fmt::format(
          "{}:{}: requirement {}: expected | ID | requirement | bound | rationale |, got {} "
          "cells",
          source, number, c[0], c.size()));
    }
    if (c[1].empty() || c[2].empty()) {
      throw RequirementError(fmt::format("{}:{}: requirement {}: empty {}", source, number, c[0],
                                         c[1].empty() ? "statement" : "bound"));
    }
    if (const auto it = seen.find(c[0]); it != seen.end()) {
      throw RequirementError(fmt::format("{}:{}: requirement {} repeated (first at line {})",
                                         source, number, c[0], it->second));
    }
    seen.emplace(c[0], number);
    out.push_back({c[0], c[1], c[2], number});
  }
  if (out.empty()) {
    throw RequirementError(
        fmt::format("{}: no requirement rows (| ID | requirement | bound | rationale |)", source));
  }
  return RequirementSet(std::move(out), source);
}

RequirementSet load_requirements(const std::filesystem::path& path) {
  std::string text;
  try {
    text = read_input_file(path, "requirements", kMaxCaseFileBytes);
  } catch (const config::ConfigError& e) {
    throw RequirementError(e.what());
  }
  return parse_requirements(text, path.string());
}

}  // namespace zenith::bench
