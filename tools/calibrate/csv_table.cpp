#include "tools/calibrate/csv_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <limits>
#include <sstream>

namespace zenith::calibrate {
namespace {

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (std::size_t k = 0; k <= line.size(); ++k) {
    if (k == line.size() || line[k] == ',') {
      out.push_back(line.substr(start, k - start));
      start = k + 1;
    }
  }
  return out;
}

}  // namespace

CsvTable CsvTable::read(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw CsvError(fmt::format("{}: cannot open the file", path.string()));
  std::stringstream text;
  text << in.rdbuf();
  return parse(text.str(), path.string());
}

CsvTable CsvTable::parse(const std::string& text, const std::string& source_name) {
  CsvTable t;
  t.source_ = source_name;
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line.empty()) {
    throw CsvError(fmt::format("{}:1: expected a header row of column names", source_name));
  }
  for (std::string_view name : split(line)) t.names_.emplace_back(name);
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const auto cells = split(line);
    if (cells.size() != t.names_.size()) {
      throw CsvError(fmt::format("{}:{}: expected {} cells as in the header, got {}", source_name,
                                 number, t.names_.size(), cells.size()));
    }
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (cells[c].empty()) {  // not known: a column the run did not record (sync_bus_s without
                               // bus.log)
        t.cells_.push_back(std::numeric_limits<double>::quiet_NaN());
        continue;
      }
      double v = 0.0;
      const auto [end, ec] = std::from_chars(cells[c].data(), cells[c].data() + cells[c].size(), v);
      if (ec != std::errc() || end != cells[c].data() + cells[c].size()) {
        throw CsvError(fmt::format("{}:{}: {}: expected a number, got \"{}\"", source_name, number,
                                   t.names_[c], cells[c]));
      }
      t.cells_.push_back(v);
    }
  }
  return t;
}

std::size_t CsvTable::column(std::string_view name) const {
  const auto it = std::find(names_.begin(), names_.end(), name);
  if (it == names_.end()) {
    throw CsvError(fmt::format("{}: no column {} (is it a bench telemetry.csv?)", source_, name));
  }
  return static_cast<std::size_t>(it - names_.begin());
}

}  // namespace zenith::calibrate
