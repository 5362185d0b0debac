#include "tools/config/param_table.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <numbers>
#include <string>

namespace zenith::config::params {

std::string Range::text() const {
  if (!gap_text.empty()) return std::string(gap_text);
  if (std::isinf(max)) return fmt::format("{} {}", min_open ? ">" : ">=", min);
  return fmt::format("in {}{}, {}{}", min_open ? '(' : '[', min, max, max_open ? ')' : ']');
}

std::string_view unit_text(Unit unit) noexcept {
  // In the order of Unit.
  constexpr std::array<std::string_view, 14> kText = {"",     "m",  "/s", "s", "s²", "°",  "°/s",
                                                      "°/s²", "ms", "s",  "",  "",   "ms", "pu/s"};
  const auto i = static_cast<std::size_t>(unit);
  return i < kText.size() ? kText[i] : "";
}

bool is_whole(Unit unit) noexcept {
  return unit == Unit::kCount || unit == Unit::kWholeMs || unit == Unit::kPuPerS;
}

double ns_per_unit(Unit unit) noexcept {
  if (unit == Unit::kMsAsNs) return 1e6;
  if (unit == Unit::kSAsNs) return 1e9;
  return 0.0;
}

namespace {
// As controller/kinematics/conventions.hpp converts, so that a value read here is bit for bit the
// one the controller computes.
constexpr double deg_to_rad(double deg) noexcept { return deg * (std::numbers::pi / 180.0); }
constexpr double rad_to_deg(double rad) noexcept { return rad * (180.0 / std::numbers::pi); }

bool is_angle(Unit unit) noexcept {
  return unit == Unit::kDegree || unit == Unit::kDegreePerS || unit == Unit::kDegreePerS2;
}
}  // namespace

double to_stored(Unit unit, double written) noexcept {
  if (is_angle(unit)) return deg_to_rad(written);
  if (const double k = ns_per_unit(unit); k > 0.0) return std::round(written * k);
  return written;
}

double to_written(Unit unit, double stored) noexcept {
  if (is_angle(unit)) return rad_to_deg(stored);
  if (const double k = ns_per_unit(unit); k > 0.0) return stored / k;
  return stored;
}

std::string range_problem(std::string_view prefix, std::string_view key, Unit unit,
                          const Range& range, double stored) {
  if (unit == Unit::kFlag) return {};
  // Angles are compared in radians with the bounds converted as the reader converts values, so
  // that a bound written in the file passes; durations as the reader checks them.
  const bool in = is_angle(unit) ? Range{deg_to_rad(range.min),
                                         deg_to_rad(range.max),
                                         range.min_open,
                                         range.max_open,
                                         kInf,
                                         -kInf,
                                         {}}
                                       .contains(stored)
                                 : range.contains(to_written(unit, stored));
  if (in) return {};
  if (!range.gap_text.empty()) {
    return fmt::format("{}{}: expected {}, got {}", prefix, key, range.text(), stored);
  }
  return fmt::format("{}{}: expected a number {}, got {}", prefix, key, range.text(),
                     to_written(unit, stored));
}

std::string unit_range_text(Unit unit, const Range& range, std::string_view label) {
  if (unit == Unit::kFlag) return "`true` \\| `false`";
  const std::string_view u = label.empty() ? unit_text(unit) : label;
  std::string text;
  if (range.gap_min <= range.gap_max) {
    // Whole numbers only: the two pieces either side of the gap.
    const auto piece = [](double lo, double hi) {
      return lo == hi ? fmt::format("{}", lo) : fmt::format("{}..{}", lo, hi);
    };
    text = fmt::format("{}, {}", piece(range.min, range.gap_min - 1.0),
                       piece(range.gap_max + 1.0, range.max));
  } else if (std::isinf(range.max)) {
    text = fmt::format("{} {}", range.min_open ? ">" : "≥", range.min);
  } else if (!range.min_open && !range.max_open) {
    text = fmt::format("{}..{}", range.min, range.max);
  } else {
    text = fmt::format("{}{}, {}{}", range.min_open ? '(' : '[', range.min, range.max,
                       range.max_open ? ')' : ']');
  }
  return u.empty() ? text : fmt::format("{} {}", text, u);
}

std::string written_text(Unit unit, double stored) {
  if (unit == Unit::kFlag) return stored != 0.0 ? "true" : "false";
  if (is_whole(unit)) return fmt::format("{}", static_cast<std::int64_t>(stored));
  const double written = to_written(unit, stored);
  for (int digits = 1; digits < 17; ++digits) {
    // Rounded to `digits`, then written as the shortest form of that double ("10", not "1e+01").
    const double rounded = std::stod(fmt::format("{:.{}g}", written, digits));
    if (to_stored(unit, rounded) == stored) return fmt::format("{}", rounded);
  }
  return fmt::format("{}", written);
}

}  // namespace zenith::config::params
