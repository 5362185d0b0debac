// Binding YAML keys to struct fields, with the unit conversions of the ACU's file (degrees to
// radians, milliseconds and seconds to nanoseconds). A section is a list of Fields; reading it
// rejects unknown and duplicate keys and leaves omitted fields at their defaults. Private to
// zenith_acu_config.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "tools/config/yaml_reader.hpp"

namespace zenith::ctl::acu_yaml {

using config::Loc;
using config::YamlReader;
using Entry = YamlReader::Entry;

inline constexpr double kInf = std::numeric_limits<double>::infinity();
/// Cap of every duration: a typo in the unit must not pass as a plausible value (or overflow).
inline constexpr double kMaxDurationMs = 3'600'000.0;
inline constexpr double kMaxDurationS = kMaxDurationMs / 1000.0;
/// Cap of every count of cycles (2.8 h at 10 ms).
inline constexpr std::int64_t kMaxCycles = 1'000'000;

/// An interval of accepted numbers, in the unit written in the file.
struct Range {
  double min = -kInf;
  double max = kInf;
  bool min_open = false;
  bool max_open = false;

  static constexpr Range above(double lo, double hi = kInf) { return {lo, hi, true, false}; }
  static constexpr Range at_least(double lo, double hi = kInf) { return {lo, hi, false, false}; }
  static constexpr Range half_open(double lo, double hi) { return {lo, hi, false, true}; }

  bool contains(double v) const noexcept;
  /// "> 0", ">= 0", "in [0, 1)".
  std::string text() const;
};

/// Reads the fields of one YAML mapping into a configuration.
class Fields {
 public:
  using Read = std::function<void(const Entry&)>;
  struct Field {
    std::string_view key;
    Read read;
  };

  explicit Fields(const YamlReader& reader) : r_(reader) {}

  /// Reads the mapping `section` into `fields`; returns the entries given, for the checks across
  /// fields (find()).
  std::vector<Entry> read(const Entry& section, const std::vector<Field>& fields) const;

  Field number(std::string_view key, double& out, Range range) const;
  Field degrees(std::string_view key, double& out_rad, Range range_deg) const;
  Field ms_as_ns(std::string_view key, std::int64_t& out_ns, Range range_ms) const;
  Field s_as_ns(std::string_view key, std::int64_t& out_ns, Range range_s) const;
  Field flag(std::string_view key, bool& out) const;
  template <typename T>
  Field integer(std::string_view key, T& out, std::int64_t min, std::int64_t max) const {
    return {key, [this, &out, min, max](const Entry& e) {
              out = static_cast<T>(r_.integer(e.value, e.loc, min, max));
            }};
  }
  /// A nested mapping, read by `read_section` into `out`.
  template <typename T>
  Field section(std::string_view key, void (*read_section)(const Fields&, const Entry&, T&),
                T& out) const {
    return {key, [this, read_section, &out](const Entry& e) { read_section(*this, e, out); }};
  }
  static Field custom(std::string_view key, Read read) { return {key, std::move(read)}; }

  /// A number in `range` (in its own unit), else an error naming the range.
  double number_in(const Entry& e, Range range) const;
  const YamlReader& reader() const noexcept { return r_; }

 private:
  std::int64_t scaled_ns(const Entry& e, Range range, double ns_per_unit) const;

  const YamlReader& r_;
};

/// The entry given for `key`, or nullptr.
const Entry* find(const std::vector<Entry>& given, std::string_view key) noexcept;
/// The location of the first of `keys` that was given, else `fallback`.
Loc loc_of(const std::vector<Entry>& given, std::initializer_list<std::string_view> keys,
           const Loc& fallback);

}  // namespace zenith::ctl::acu_yaml
