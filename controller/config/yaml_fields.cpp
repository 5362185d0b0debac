#include "controller/config/yaml_fields.hpp"

#include <fmt/format.h>

#include <cmath>
#include <utility>

#include "controller/kinematics/conventions.hpp"

namespace zenith::ctl::acu_yaml {

std::vector<Entry> Fields::read(const Entry& section, const std::vector<Field>& fields) const {
  std::vector<std::string_view> keys;
  keys.reserve(fields.size());
  for (const Field& f : fields) keys.push_back(f.key);
  std::vector<Entry> given = r_.mapping(section.value, section.loc, keys);
  for (const Entry& e : given) {
    for (const Field& f : fields) {
      if (f.key == e.key) f.read(e);
    }
  }
  return given;
}

double Fields::number_in(const Entry& e, Range range) const {
  const double v = r_.number(e.value, e.loc);
  if (!range.contains(v)) r_.expected(e.value, e.loc, "a number " + range.text());
  return v;
}

std::int64_t Fields::scaled_ns(const Entry& e, Range range, double ns_per_unit) const {
  const double v = number_in(e, range);
  const auto ns = static_cast<std::int64_t>(std::llround(v * ns_per_unit));
  // A value in range can still round to 0 ns (1e-7 ms where > 0 is asked).
  if (!range.contains(static_cast<double>(ns) / ns_per_unit)) {
    r_.expected(e.value, e.loc, fmt::format("a number {} in whole nanoseconds", range.text()));
  }
  return ns;
}

Fields::Field Fields::number(std::string_view key, double& out, Range range) const {
  return {key, [this, &out, range](const Entry& e) { out = number_in(e, range); }};
}

Fields::Field Fields::degrees(std::string_view key, double& out_rad, Range range_deg) const {
  return {key, [this, &out_rad, range_deg](const Entry& e) {
            out_rad = deg_to_rad(number_in(e, range_deg));
          }};
}

Fields::Field Fields::ms_as_ns(std::string_view key, std::int64_t& out_ns, Range range_ms) const {
  return {key, [this, &out_ns, range_ms](const Entry& e) { out_ns = scaled_ns(e, range_ms, 1e6); }};
}

Fields::Field Fields::s_as_ns(std::string_view key, std::int64_t& out_ns, Range range_s) const {
  return {key, [this, &out_ns, range_s](const Entry& e) { out_ns = scaled_ns(e, range_s, 1e9); }};
}

Fields::Field Fields::flag(std::string_view key, bool& out) const {
  return {key, [this, &out](const Entry& e) { out = r_.boolean(e.value, e.loc); }};
}

const Entry* find(const std::vector<Entry>& given, std::string_view key) noexcept {
  for (const Entry& e : given) {
    if (e.key == key) return &e;
  }
  return nullptr;
}

Loc loc_of(const std::vector<Entry>& given, std::initializer_list<std::string_view> keys,
           const Loc& fallback) {
  for (const std::string_view key : keys) {
    if (const Entry* e = find(given, key)) return e->loc;
  }
  return fallback;
}

}  // namespace zenith::ctl::acu_yaml
