// Binding YAML keys to struct fields, with the unit conversions of the ACU's file (degrees to
// radians, milliseconds and seconds to nanoseconds). A section is a list of Fields; reading it
// rejects unknown and duplicate keys and leaves omitted fields at their defaults. Private to
// zenith_acu_config.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "tools/config/param_table.hpp"
#include "tools/config/yaml_reader.hpp"

namespace zenith::ctl::acu_yaml {

using config::Loc;
using config::YamlReader;
using Entry = YamlReader::Entry;

using config::params::kInf;
using config::params::kMaxCycles;
using config::params::kMaxDurationMs;
using config::params::kMaxDurationS;
using config::params::Range;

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
  /// An integer in `range`, its gap included (Range::with_gap).
  template <typename T>
  Field whole(std::string_view key, T& out, Range range) const {
    return {key, [this, &out, range](const Entry& e) {
              const std::int64_t v =
                  r_.integer(e.value, e.loc, static_cast<std::int64_t>(range.min),
                             static_cast<std::int64_t>(range.max));
              if (range.in_gap(static_cast<double>(v))) r_.expected(e.value, e.loc, range.gap_text);
              out = static_cast<T>(v);
            }};
  }
  /// A nested mapping, read by `read_section` into `out`.
  template <typename T>
  Field section(std::string_view key, void (*read_section)(const Fields&, const Entry&, T&),
                T& out) const {
    return {key, [this, read_section, &out](const Entry& e) { read_section(*this, e, out); }};
  }
  static Field custom(std::string_view key, Read read) { return {key, std::move(read)}; }
  /// The fields of a parameter table (tools/config/param_table.hpp), read into `out`.
  template <class S>
  std::vector<Field> params(std::span<const config::params::Param<S>> table, S& out) const {
    std::vector<Field> fields;
    for (const config::params::Param<S>& p : table) {
      fields.push_back(std::visit([&](auto m) { return param(p, out.*m); }, p.member));
    }
    return fields;
  }

  /// A number in `range` (in its own unit), else an error naming the range.
  double number_in(const Entry& e, Range range) const;
  const YamlReader& reader() const noexcept { return r_; }

 private:
  template <class S, class V>
  Field param(const config::params::Param<S>& p, V& out) const {
    using config::params::Unit;
    if constexpr (std::is_same_v<V, double>) {
      const bool angle =
          p.unit == Unit::kDegree || p.unit == Unit::kDegreePerS || p.unit == Unit::kDegreePerS2;
      return angle ? degrees(p.key, out, p.range) : number(p.key, out, p.range);
    } else if constexpr (std::is_same_v<V, std::int64_t>) {
      if (p.unit == Unit::kMsAsNs) return ms_as_ns(p.key, out, p.range);
      if (p.unit == Unit::kSAsNs) return s_as_ns(p.key, out, p.range);
      return whole(p.key, out, p.range);
    } else if constexpr (std::is_same_v<V, bool>) {
      return flag(p.key, out);
    } else {
      return whole(p.key, out, p.range);
    }
  }
  std::int64_t scaled_ns(const Entry& e, Range range, double ns_per_unit) const;

  const YamlReader& r_;
};

/// The entry given for `key`, or nullptr.
const Entry* find(const std::vector<Entry>& given, std::string_view key) noexcept;
/// The location of the first of `keys` that was given, else `fallback`.
Loc loc_of(const std::vector<Entry>& given, std::initializer_list<std::string_view> keys,
           const Loc& fallback);

}  // namespace zenith::ctl::acu_yaml
