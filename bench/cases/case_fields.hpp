// What the readers of a case file share (case_loader.cpp, trajectory_loader.cpp): the entries
// of a mapping looked up by key, and the numbers of a case checked against its bounds
// (case_bounds.hpp). Private to zenith_bench_cases.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "bench/cases/test_case.hpp"
#include "tools/config/yaml_reader.hpp"

namespace zenith::bench::case_yaml {

using config::ConfigError;
using config::Loc;
using config::YamlReader;
using Entry = YamlReader::Entry;

/// The entries of a mapping read with YamlReader::mapping, looked up by key.
class Fields {
 public:
  Fields(const YamlReader& r, const YAML::Node& node, const Loc& loc,
         const std::vector<std::string_view>& allowed)
      : r_(r), loc_(loc), entries_(r.mapping(node, loc, allowed)) {}

  const Entry* find(std::string_view key) const {
    for (const Entry& e : entries_) {
      if (e.key == key) return &e;
    }
    return nullptr;
  }
  const Entry& require(std::string_view key) const {
    if (const Entry* e = find(key)) return *e;
    r_.fail(loc_.child(key, loc_.line), "missing required field");
  }
  const Loc& loc() const { return loc_; }

 private:
  const YamlReader& r_;
  Loc loc_;
  std::vector<Entry> entries_;
};

/// A scalar of [a-z0-9] and the characters of `extra`, else an error expecting `what`.
std::string identifier(const YamlReader& r, const Entry& e, std::string_view extra,
                       std::string_view what);
double azimuth(const YamlReader& r, const Entry& e);    ///< [0, 360)
double elevation(const YamlReader& r, const Entry& e);  ///< [-90, 90]
double positive(const YamlReader& r, const Entry& e);
double non_negative(const YamlReader& r, const Entry& e);
/// A length of time in (0, kMaxLongCaseDurationS]: no time of a case goes beyond the longest
/// case.
double positive_time(const YamlReader& r, const Entry& e);
double non_negative_time(const YamlReader& r, const Entry& e);
/// In [kMinCaseDurationS, kMaxCaseDurationS], or up to kMaxLongCaseDurationS when the case's
/// record allows it (`long_record`: long_record_allowed, case_record.hpp).
double case_duration(const YamlReader& r, const Entry& e, bool long_record);
/// A mapping {az_deg, el_deg}.
SiteDeg site(const YamlReader& r, const Entry& e);
/// An azimuth in [0, 360).
double wrap_deg(double deg);

}  // namespace zenith::bench::case_yaml
