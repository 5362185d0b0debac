#include "bench/cases/case_fields.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "bench/cases/case_bounds.hpp"

namespace zenith::bench::case_yaml {

namespace {

bool matches(std::string_view text, std::string_view extra) {
  if (text.empty()) return false;
  return std::all_of(text.begin(), text.end(), [&](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
           extra.find(c) != std::string_view::npos;
  });
}

}  // namespace

std::string identifier(const YamlReader& r, const Entry& e, std::string_view extra,
                       std::string_view what) {
  if (!e.value.IsScalar() || !matches(e.value.Scalar(), extra)) r.expected(e.value, e.loc, what);
  return e.value.Scalar();
}

double azimuth(const YamlReader& r, const Entry& e) {
  const double v = r.number(e.value, e.loc);
  if (v < 0.0 || v >= 360.0) r.expected(e.value, e.loc, "an azimuth in [0, 360)");
  return v;
}

double elevation(const YamlReader& r, const Entry& e) {
  return r.number_in(e.value, e.loc, -90.0, 90.0);
}

double positive(const YamlReader& r, const Entry& e) {
  const double v = r.number(e.value, e.loc);
  if (!(v > 0.0)) r.expected(e.value, e.loc, "a number > 0");
  return v;
}

double non_negative(const YamlReader& r, const Entry& e) {
  const double v = r.number(e.value, e.loc);
  if (v < 0.0) r.expected(e.value, e.loc, "a number >= 0");
  return v;
}

namespace {

double within_longest_case(const YamlReader& r, const Entry& e, double v) {
  if (v > kMaxLongCaseDurationS) {
    r.expected(e.value, e.loc,
               fmt::format("at most {} s (the longest case; docs/test-cases.md, \"Bounds\")",
                           kMaxLongCaseDurationS));
  }
  return v;
}

}  // namespace

double positive_time(const YamlReader& r, const Entry& e) {
  return within_longest_case(r, e, positive(r, e));
}

double non_negative_time(const YamlReader& r, const Entry& e) {
  return within_longest_case(r, e, non_negative(r, e));
}

double case_duration(const YamlReader& r, const Entry& e, bool long_record) {
  const double v = r.number(e.value, e.loc);
  if (v < kMinCaseDurationS) {
    r.fail(e.loc, fmt::format("expected at least {} s, got {}: the timing metrics leave out the "
                              "first second (start-up) and need one more (docs/test-cases.md, "
                              "\"Bounds\")",
                              kMinCaseDurationS, YamlReader::describe(e.value)));
  }
  if (long_record && v > kMaxLongCaseDurationS) {
    r.fail(e.loc, fmt::format("expected at most {} s, got {}: a day, the longest case, even "
                              "decimated (docs/test-cases.md, \"Bounds\")",
                              kMaxLongCaseDurationS, YamlReader::describe(e.value)));
  }
  if (!long_record && v > kMaxCaseDurationS) {
    r.fail(e.loc,
           fmt::format("expected at most {} s, got {}: a run reserves its recording up "
                       "front, some 160 kB per second of case, within {} GiB; a "
                       "virtual-time case with record: {{every_s: >= {}, bus_log: false}} "
                       "may last {} s (docs/test-cases.md, \"Bounds\")",
                       kMaxCaseDurationS, YamlReader::describe(e.value),
                       kRecordingBudgetBytes >> 30, kMinLongCaseEveryS, kMaxLongCaseDurationS));
  }
  return v;
}

SiteDeg site(const YamlReader& r, const Entry& e) {
  const Fields f(r, e.value, e.loc, {"az_deg", "el_deg"});
  if (!e.value.IsMap()) r.expected(e.value, e.loc, "a mapping {az_deg, el_deg}");
  return {azimuth(r, f.require("az_deg")), elevation(r, f.require("el_deg"))};
}

double wrap_deg(double deg) {
  const double w = std::fmod(deg, 360.0);
  return w < 0.0 ? w + 360.0 : (w >= 360.0 ? 0.0 : w);
}

}  // namespace zenith::bench::case_yaml
