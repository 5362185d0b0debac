#include "bench/cases/ephemeris_csv.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <string_view>

#include "bench/cases/case_bounds.hpp"
#include "bench/cases/excerpt.hpp"
#include "bench/cases/line_reader.hpp"
#include "tools/config/yaml_reader.hpp"

namespace zenith::bench {
namespace {

constexpr std::string_view kHeader = "t_s,az_deg,el_deg";

[[noreturn]] void fail(const std::string& source, std::size_t line, std::string_view field,
                       std::string_view what) {
  if (field.empty()) throw config::ConfigError(fmt::format("{}:{}: {}", source, line, what));
  throw config::ConfigError(fmt::format("{}:{}: {}: {}", source, line, field, what));
}

double parse_number(std::string_view text, const std::string& source, std::size_t line,
                    std::string_view field) {
  std::string_view t = text;
  while (!t.empty() && (t.front() == ' ' || t.front() == '\t')) t.remove_prefix(1);
  while (!t.empty() && (t.back() == ' ' || t.back() == '\t')) t.remove_suffix(1);
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (t.empty() || ec != std::errc{} || end != t.data() + t.size() || !std::isfinite(value)) {
    fail(source, line, field, fmt::format("expected a number, got {}", quoted_excerpt(text)));
  }
  return value;
}

// The table line by line, each checked as it comes: a file of a million rows stops at the
// first row beyond kMaxTableRows.
class EphemerisParser {
 public:
  explicit EphemerisParser(std::string source) : source_(std::move(source)) {}

  void line(std::string_view row, std::size_t bytes, std::size_t number) {
    last_line_ = number;
    if (!row.empty() && row.back() == '\r' && bytes == row.size()) {
      row.remove_suffix(1);
      --bytes;
    }
    if (bytes > kMaxCsvLineBytes) {
      fail(source_, number, "",
           fmt::format("a line of {} bytes, more than a row can be ({}): {}", bytes,
                       kMaxCsvLineBytes, quoted_excerpt(row, bytes)));
    }
    if (!header_) {
      if (row != kHeader) {
        fail(source_, number, "",
             fmt::format("expected the header {:?}, got {}", kHeader, quoted_excerpt(row, bytes)));
      }
      header_ = true;
      return;
    }
    if (row.empty()) return;
    if (points_.size() == kMaxTableRows) {
      fail(source_, number, "",
           fmt::format("more than {} rows: the controller takes at most that many (its default "
                       "max_track_points; docs/test-cases.md, \"Bounds\")",
                       kMaxTableRows));
    }
    std::string_view cells[3];
    std::size_t count = 0;
    for (std::size_t start = 0;;) {
      const std::size_t comma = row.find(',', start);
      if (count < 3) {
        cells[count] = row.substr(start, comma == std::string_view::npos ? comma : comma - start);
      }
      ++count;
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (count != 3) {
      fail(source_, number, "",
           fmt::format("expected 3 comma-separated values (t_s,az_deg,el_deg), got {}", count));
    }
    TablePoint p;
    p.t_s = parse_number(cells[0], source_, number, "t_s");
    p.az_deg = parse_number(cells[1], source_, number, "az_deg");
    p.el_deg = parse_number(cells[2], source_, number, "el_deg");
    if (p.t_s < 0.0) fail(source_, number, "t_s", fmt::format("must be >= 0, got {}", p.t_s));
    if (p.t_s > kMaxLongCaseDurationS) {
      fail(source_, number, "t_s",
           fmt::format("must be at most {} (the longest case), got {}", kMaxLongCaseDurationS,
                       p.t_s));
    }
    if (!points_.empty() && !(p.t_s > points_.back().t_s)) {
      fail(source_, number, "t_s",
           fmt::format("must be strictly increasing, got {} after {} (line {})", p.t_s,
                       points_.back().t_s, previous_line_));
    }
    if (p.az_deg < 0.0 || p.az_deg >= 360.0) {
      fail(source_, number, "az_deg", fmt::format("expected [0, 360), got {}", p.az_deg));
    }
    if (p.el_deg < -90.0 || p.el_deg > 90.0) {
      fail(source_, number, "el_deg", fmt::format("expected [-90, 90], got {}", p.el_deg));
    }
    points_.push_back(p);
    previous_line_ = number;
  }

  std::vector<TablePoint> finish() {
    if (!header_) {
      fail(source_, 1, "", fmt::format("expected the header {:?}, got nothing", kHeader));
    }
    if (points_.empty()) {
      fail(source_, last_line_, "", "expected at least one row after the header");
    }
    return std::move(points_);
  }

 private:
  std::string source_;
  std::vector<TablePoint> points_;
  std::size_t previous_line_ = 0;
  std::size_t last_line_ = 0;
  bool header_ = false;
};

}  // namespace

std::vector<TablePoint> parse_ephemeris_csv(const std::string& text,
                                            const std::string& source_name) {
  EphemerisParser parser(source_name);
  std::size_t number = 0;
  for (std::size_t start = 0; start < text.size();) {
    const std::size_t newline = text.find('\n', start);
    const std::size_t end = newline == std::string::npos ? text.size() : newline;
    const std::string_view row(text.data() + start, end - start);
    parser.line(row, row.size(), ++number);
    start = end + 1;
  }
  return parser.finish();
}

std::vector<TablePoint> load_ephemeris_csv(const std::filesystem::path& path) {
  InputFile file(path, "ephemeris");
  LineReader lines(file, kMaxCsvLineBytes + 1);
  EphemerisParser parser(path.string());
  InputLine line;
  while (lines.next(line)) parser.line(line.text, line.bytes, line.number);
  return parser.finish();
}

std::string format_ephemeris_csv(const std::vector<TablePoint>& points) {
  std::string out = fmt::format("{}\n", kHeader);
  for (const TablePoint& p : points) out += fmt::format("{},{},{}\n", p.t_s, p.az_deg, p.el_deg);
  return out;
}

}  // namespace zenith::bench
