// The table of the nominal dimensions, and the geometry section's docs rows.
#include "plant/kinematics/geometry_param_tables.hpp"

#include <fmt/format.h>

namespace zenith::plant::params {
namespace {

using G = GeometryConfig;
const std::array<Param<G>, 3> kGeometry{{
    {"hinge_radius_m", Unit::kNone, Range::above(0.0), "nominal R of both hinge circles",
     &G::hinge_radius_m, "m"},
    {"link_length_m", Unit::kNone, Range::above(0.0), "nominal L of all six links",
     &G::link_length_m, "m"},
    {"platform_separation_m", Unit::kNone, Range::above(0.0),
     "home-pose H; also < 2 × link_length_m", &G::platform_separation_m, "m"},
}};

template <class Keys>
std::vector<std::string_view> keys_of(const Keys& keys, std::vector<std::string_view> more) {
  std::vector<std::string_view> all;
  for (const auto& k : keys) all.push_back(k.key);
  all.insert(all.end(), more.begin(), more.end());
  return all;
}

std::string number_text(double v) { return written_text(Unit::kNone, v); }

// A GeometryKey's row with `values` (its `count` numbers).
DocRow key_row(std::string_view prefix, const GeometryKey& k, const double* values) {
  std::string bound(k.bound);
  if (bound.empty() && k.unit == "rad") bound = fmt::format("each within ±{}", kMaxErrorAngle_rad);
  std::string range = k.count == 1 ? fmt::format("{} ({})", bound, k.unit)
                                   : fmt::format("{} numbers, {}", k.count, k.unit);
  if (k.count > 1 && !bound.empty()) range += ", " + bound;
  std::string value = k.count == 1 ? "" : "[";
  for (int i = 0; i < k.count; ++i) value += (i ? ", " : "") + number_text(values[i]);
  if (k.count > 1) value += "]";
  return {fmt::format("{}{}", prefix, k.key), range, value, k.meaning};
}

}  // namespace

std::span<const Param<GeometryConfig>> geometry_params() { return kGeometry; }

std::vector<std::string_view> geometry_keys() {
  std::vector<std::string_view> keys = keys_of(kGeometry, keys_of(kErrorKeys, {}));
  keys.push_back("legs");
  return keys;
}
std::vector<std::string_view> leg_keys() { return keys_of(kLegKeys, {}); }

std::vector<DocRow> geometry_rows(const GeometryConfig& g) {
  std::vector<DocRow> rows;
  append_rows(rows, geometry_params(), g, "");
  const GeometryErrors& e = g.errors;
  rows.push_back(key_row("", kErrorKeys[0], &e.lower_hinge_radius_error_m));
  rows.push_back(key_row("", kErrorKeys[1], &e.upper_hinge_radius_error_m));
  rows.push_back(key_row("", kErrorKeys[2], e.boresight_offset_rad.data()));
  rows.push_back({"legs", "absent, or a list of exactly 3 mappings (legs 1, 2, 3)", "",
                  "per-leg errors, the keys below"});
  const LegErrors& l = e.legs[0];
  const std::array<const double*, 6> values = {
      l.lower_hinge_offset_m.data(), l.upper_hinge_offset_m.data(), l.lower_axis_tilt_rad.data(),
      l.upper_axis_tilt_rad.data(),  &l.lower_link_error_m,         &l.upper_link_error_m};
  for (std::size_t i = 0; i < kLegKeys.size(); ++i) {
    rows.push_back(key_row("legs[].", kLegKeys[i], values[i]));
  }
  return rows;
}

}  // namespace zenith::plant::params
