// A configuration parameter declared once: its key in the YAML file, the unit it is written in,
// the range it must lie in, a one-line meaning and the struct field it sets. The file readers, the
// range checks of the validate() functions, the docs tables (docs/acu-config.md, docs/plant.md)
// and the example file (controller/config/examples/acu.yaml) all come from such tables, as the
// CAN frames come from can_frames/frames/frame_table.hpp. Used by the controller and the plant,
// so it depends on neither.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace zenith::config::params {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
/// Cap of every duration: a typo in the unit must not pass as a plausible value (or overflow).
inline constexpr double kMaxDurationMs = 3'600'000.0;
inline constexpr double kMaxDurationS = kMaxDurationMs / 1000.0;
/// Cap of every count of cycles (2.8 h at 10 ms).
inline constexpr std::int64_t kMaxCycles = 1'000'000;

/// An interval of accepted numbers, in the unit written in the file, optionally with a hole of
/// whole numbers (CiA 301's reserved values).
struct Range {
  double min = -kInf;
  double max = kInf;
  bool min_open = false;
  bool max_open = false;
  double gap_min = kInf;  ///< gap_min..gap_max (both included) is refused; none by default
  double gap_max = -kInf;
  std::string_view gap_text;  ///< what is accepted, said in the file's terms ("0 or 2..240")

  static constexpr Range above(double lo, double hi = kInf) {
    return {lo, hi, true, false, kInf, -kInf, {}};
  }
  static constexpr Range at_least(double lo, double hi = kInf) {
    return {lo, hi, false, false, kInf, -kInf, {}};
  }
  static constexpr Range half_open(double lo, double hi) {
    return {lo, hi, false, true, kInf, -kInf, {}};
  }
  /// lo..hi without gap_lo..gap_hi, `text` saying what is left.
  static constexpr Range with_gap(double lo, double hi, double gap_lo, double gap_hi,
                                  std::string_view text) {
    return {lo, hi, false, false, gap_lo, gap_hi, text};
  }

  constexpr bool in_gap(double v) const noexcept { return v >= gap_min && v <= gap_max; }
  constexpr bool contains(double v) const noexcept {
    const bool above_min = min_open ? v > min : v >= min;
    const bool below_max = max_open ? v < max : v <= max;
    return above_min && below_max && !in_gap(v);
  }
  /// "> 0", ">= 0", "in [0, 1)"; gap_text when there is a gap.
  std::string text() const;
};

/// How a value is written in the file and stored in the struct.
enum class Unit {
  kNone,         ///< a plain number, stored as written
  kMetre,        ///< m
  kPerSecond,    ///< 1/s
  kSecond,       ///< s, stored in seconds
  kSecond2,      ///< s²
  kDegree,       ///< °, stored in radians
  kDegreePerS,   ///< °/s, stored in rad/s
  kDegreePerS2,  ///< °/s², stored in rad/s²
  kMsAsNs,       ///< ms, stored in whole nanoseconds
  kSAsNs,        ///< s, stored in whole nanoseconds
  kCount,        ///< a whole number
  kFlag,         ///< true or false
  kWholeMs,      ///< a whole number of ms, stored as written (a value sent to a node)
  kPuPerS,       ///< drive position units per second, a whole number
};

/// Whether values of `unit` are whole numbers.
bool is_whole(Unit unit) noexcept;

/// The unit as the docs write it ("°/s"), empty for kNone, kCount and kFlag.
std::string_view unit_text(Unit unit) noexcept;
/// Nanoseconds per written unit for kMsAsNs and kSAsNs, else 0.
double ns_per_unit(Unit unit) noexcept;
/// A written value as stored (degrees to radians; durations are rounded by the reader).
double to_stored(Unit unit, double written) noexcept;
/// A stored value as written (radians to degrees, nanoseconds to ms or s).
double to_written(Unit unit, double stored) noexcept;

/// One key of a section of struct S.
template <class S>
struct Param {
  std::string_view key;
  Unit unit;
  Range range;  ///< in the written unit
  std::string_view meaning;
  std::variant<double S::*, std::int64_t S::*, std::size_t S::*, int S::*, bool S::*,
               std::uint8_t S::*, std::uint16_t S::*, std::uint32_t S::*>
      member;
  /// The unit as the docs write it where `unit` names none (the plant's SI units, stored as
  /// written).
  std::string_view label = {};

  /// The field's value as a double, in the stored unit.
  double stored(const S& s) const {
    return std::visit([&](auto m) { return static_cast<double>(s.*m); }, member);
  }
};

/// Empty when `stored` (in the stored unit) is in `range` (in the written unit), else
/// "<prefix><key>: expected a number <range>, got <value as written>".
std::string range_problem(std::string_view prefix, std::string_view key, Unit unit,
                          const Range& range, double stored);

/// The problem of the first parameter of `table` whose value in `s` is out of its range; empty
/// when all are in.
template <class S>
std::string check_ranges(std::span<const Param<S>> table, const S& s, std::string_view prefix) {
  for (const Param<S>& p : table) {
    if (std::string problem = range_problem(prefix, p.key, p.unit, p.range, p.stored(s));
        !problem.empty()) {
      return problem;
    }
  }
  return {};
}

/// A row of the docs table and of the example file.
struct DocRow {
  std::string key;  ///< the YAML path below the section, e.g. "gains.kp"
  std::string unit_range;
  std::string default_text;  ///< as written in the file
  std::string_view meaning;
};

/// "0..10 °", "> 0 m", "[0, 1)": the range in the docs' form with the unit (`label` where the
/// unit names none).
std::string unit_range_text(Unit unit, const Range& range, std::string_view label = {});
/// The shortest decimal that the reader turns back into `stored` exactly.
std::string written_text(Unit unit, double stored);

template <class S>
void append_rows(std::vector<DocRow>& rows, std::span<const Param<S>> table, const S& s,
                 std::string_view prefix) {
  for (const Param<S>& p : table) {
    rows.push_back({std::string(prefix) + std::string(p.key),
                    unit_range_text(p.unit, p.range, p.label), written_text(p.unit, p.stored(s)),
                    p.meaning});
  }
}

}  // namespace zenith::config::params
