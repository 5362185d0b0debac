#include "bench/cases/ephemeris_csv.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string_view>

#include "tools/config/yaml_reader.hpp"

namespace zenith::bench {
namespace {

constexpr std::string_view kHeader = "t_s,az_deg,el_deg";

[[noreturn]] void fail(const std::string& source, int line, std::string_view field,
                       std::string_view what) {
  if (field.empty()) throw config::ConfigError(fmt::format("{}:{}: {}", source, line, what));
  throw config::ConfigError(fmt::format("{}:{}: {}: {}", source, line, field, what));
}

double parse_number(std::string_view text, const std::string& source, int line,
                    std::string_view field) {
  std::string_view t = text;
  while (!t.empty() && (t.front() == ' ' || t.front() == '\t')) t.remove_prefix(1);
  while (!t.empty() && (t.back() == ' ' || t.back() == '\t')) t.remove_suffix(1);
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (t.empty() || ec != std::errc{} || end != t.data() + t.size() || !std::isfinite(value)) {
    fail(source, line, field, fmt::format("expected a number, got {:?}", std::string(text)));
  }
  return value;
}

}  // namespace

std::vector<TablePoint> parse_ephemeris_csv(const std::string& text,
                                            const std::string& source_name) {
  std::vector<TablePoint> points;
  std::istringstream in(text);
  std::string raw;
  int line = 0;
  int previous_line = 0;
  bool header = false;
  while (std::getline(in, raw)) {
    ++line;
    std::string_view row = raw;
    if (!row.empty() && row.back() == '\r') row.remove_suffix(1);
    if (!header) {
      if (row != kHeader) {
        fail(source_name, line, "",
             fmt::format("expected the header {:?}, got {:?}", kHeader, std::string(row)));
      }
      header = true;
      continue;
    }
    if (row.empty()) continue;
    std::vector<std::string_view> cells;
    for (std::size_t start = 0;;) {
      const std::size_t comma = row.find(',', start);
      cells.push_back(row.substr(start, comma == std::string_view::npos ? comma : comma - start));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (cells.size() != 3) {
      fail(source_name, line, "",
           fmt::format("expected 3 comma-separated values (t_s,az_deg,el_deg), got {}",
                       cells.size()));
    }
    TablePoint p;
    p.t_s = parse_number(cells[0], source_name, line, "t_s");
    p.az_deg = parse_number(cells[1], source_name, line, "az_deg");
    p.el_deg = parse_number(cells[2], source_name, line, "el_deg");
    if (p.t_s < 0.0) fail(source_name, line, "t_s", fmt::format("must be >= 0, got {}", p.t_s));
    if (!points.empty() && !(p.t_s > points.back().t_s)) {
      fail(source_name, line, "t_s",
           fmt::format("must be strictly increasing, got {} after {} (line {})", p.t_s,
                       points.back().t_s, previous_line));
    }
    if (p.az_deg < 0.0 || p.az_deg >= 360.0) {
      fail(source_name, line, "az_deg", fmt::format("expected [0, 360), got {}", p.az_deg));
    }
    if (p.el_deg < -90.0 || p.el_deg > 90.0) {
      fail(source_name, line, "el_deg", fmt::format("expected [-90, 90], got {}", p.el_deg));
    }
    points.push_back(p);
    previous_line = line;
  }
  if (!header)
    fail(source_name, 1, "", fmt::format("expected the header {:?}, got nothing", kHeader));
  if (points.empty()) fail(source_name, line, "", "expected at least one row after the header");
  return points;
}

std::vector<TablePoint> load_ephemeris_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw config::ConfigError(fmt::format("{}: cannot open the file", path.string()));
  std::stringstream text;
  text << in.rdbuf();
  return parse_ephemeris_csv(text.str(), path.string());
}

std::string format_ephemeris_csv(const std::vector<TablePoint>& points) {
  std::string out = fmt::format("{}\n", kHeader);
  for (const TablePoint& p : points) out += fmt::format("{},{},{}\n", p.t_s, p.az_deg, p.el_deg);
  return out;
}

}  // namespace zenith::bench
