// YAML reader of the plant-model config: profile + overrides, table-driven, with
// file:line:field messages (see the header).
#include "plant/physics/plant_config.hpp"

#include "plant/physics/plant_param_tables.hpp"
#include "tools/config/yaml_reader.hpp"

#include <fmt/format.h>

#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace zenith::plant {
namespace {

using config::Loc;
using Reader = config::YamlReader;

// A field of struct T: its key and how to read it into T.
template <class T>
struct Field {
  std::string_view key;
  std::function<void(const Reader&, const YAML::Node&, const Loc&, T&)> read;
};

template <class T>
Field<T> num(std::string_view key, double T::*member, double lo, double hi) {
  return {key, [=](const Reader& r, const YAML::Node& n, const Loc& l, T& t) {
            t.*member = r.number_within(n, l, lo, hi);
          }};
}

template <class T, class Int>
Field<T> integer(std::string_view key, Int T::*member, Int lo, Int hi) {
  return {key, [=](const Reader& r, const YAML::Node& n, const Loc& l, T& t) {
            if constexpr (std::is_unsigned_v<Int>) {
              t.*member = static_cast<Int>(r.unsigned_integer(n, l, lo, hi));
            } else {
              t.*member = static_cast<Int>(r.integer(n, l, lo, hi));
            }
          }};
}

// A fixed-length list of numbers: std::array<double, N> or Eigen::Vector3d.
template <class T, class V, int N>
Field<T> list(std::string_view key, V T::*member, double lo, double hi) {
  return {key, [=](const Reader& r, const YAML::Node& n, const Loc& l, T& t) {
            if (!n.IsSequence() || n.size() != static_cast<std::size_t>(N)) {
              r.expected(n, l, fmt::format("a list of {} numbers", N));
            }
            for (int k = 0; k < N; ++k) {
              const YAML::Node item = n[static_cast<std::size_t>(k)];
              (t.*member)[k] =
                  r.number_within(item, l.index(k, Reader::line_of(item, l.line)), lo, hi);
            }
          }};
}

// The two fractions of a ToleranceDraw.
template <class T>
Field<T> draw(std::string_view key, ToleranceDraw T::*member) {
  return {key, [=](const Reader& r, const YAML::Node& n, const Loc& l, T& t) {
            ToleranceDraw d = t.*member;
            for (const auto& e : r.mapping(n, l, {"min_fraction", "max_fraction"})) {
              (e.key == "min_fraction" ? d.min_fraction : d.max_fraction) = r.number_within(
                  e.value, e.loc, params::kDrawFraction.min, params::kDrawFraction.max);
            }
            if (d.min_fraction > d.max_fraction) {
              r.fail(l, fmt::format("expected min_fraction <= max_fraction, got {} > {}",
                                    d.min_fraction, d.max_fraction));
            }
            t.*member = d;
          }};
}

template <class T>
Field<T> flag(std::string_view key, bool T::*member) {
  return {key, [=](const Reader& r, const YAML::Node& n, const Loc& l, T& t) {
            t.*member = r.boolean(n, l);
          }};
}

// The fields of a parameter table (plant_param_tables.hpp), each read within its range.
template <class T>
std::vector<Field<T>> from_table(std::span<const params::Param<T>> table) {
  std::vector<Field<T>> fields;
  for (const params::Param<T>& p : table) {
    std::visit(
        [&](auto member) {
          using V = std::remove_reference_t<decltype(std::declval<T&>().*member)>;
          if constexpr (std::is_same_v<V, double>) {
            fields.push_back(num(p.key, member, p.range.min, p.range.max));
          } else if constexpr (std::is_same_v<V, bool>) {
            fields.push_back(flag(p.key, member));
          } else {
            fields.push_back(integer<T, V>(p.key, member, static_cast<V>(p.range.min),
                                           static_cast<V>(p.range.max)));
          }
        },
        p.member);
  }
  return fields;
}

// `fields` with `more` inserted before the field `before` (the file's order of keys).
template <class T>
std::vector<Field<T>> with(std::vector<Field<T>> fields, std::string_view before,
                           std::vector<Field<T>> more) {
  auto at = fields.begin();
  while (at != fields.end() && at->key != before) ++at;
  fields.insert(at, more.begin(), more.end());
  return fields;
}

template <class T, class V, int N>
Field<T> list(const params::ListParam& p, V T::*member) {
  return list<T, V, N>(p.key, member, p.range.min, p.range.max);
}

template <class T>
std::vector<std::string_view> keys_of(const std::vector<Field<T>>& fields,
                                      std::initializer_list<std::string_view> extra = {}) {
  std::vector<std::string_view> keys;
  for (const auto& f : fields) keys.push_back(f.key);
  keys.insert(keys.end(), extra.begin(), extra.end());
  return keys;
}

// A mapping read field by field into a member struct S of T.
template <class T, class S>
Field<T> section(std::string_view key, S T::*member, const std::vector<Field<S>>& (*fields)()) {
  return {key, [=](const Reader& r, const YAML::Node& n, const Loc& l, T& t) {
            const auto& fs = fields();
            for (const auto& e : r.mapping(n, l, keys_of(fs))) {
              for (const auto& f : fs) {
                if (f.key == e.key) f.read(r, e.value, e.loc, t.*member);
              }
            }
          }};
}

const std::vector<Field<DriveParams>>& drive_fields() {
  using D = DriveParams;
  static const std::vector<Field<D>> fields =
      with(from_table(params::drive_params()), "max_motor_speed_rad_s",
           {list<D, std::array<double, 2>, 2>(params::kTransmissionErrorArcsec,
                                              &D::transmission_error_arcsec),
            list<D, std::array<double, 2>, 2>(params::kTransmissionErrorPhase,
                                              &D::transmission_error_phase_rad)});
  return fields;
}

const std::vector<Field<UpperEncoderParams>>& upper_encoder_fields() {
  static const auto fields = from_table(params::upper_encoder_params());
  return fields;
}

const std::vector<Field<MotorEncoderParams>>& motor_encoder_fields() {
  static const auto fields = from_table(params::motor_encoder_params());
  return fields;
}

const std::vector<Field<GeometryTolerances>>& tolerance_fields() {
  static const auto fields = from_table(params::tolerance_params());
  return fields;
}

const std::vector<Field<JointClearanceParams>>& clearance_fields() {
  using C = JointClearanceParams;
  static const std::vector<Field<C>> fields =
      with(with(from_table(params::clearance_params()), "tolerance_m",
                {list<C, std::array<double, 3>, 3>(params::kClearanceRadial, &C::radial_m)}),
           "contact_force_N", {draw("draw", &C::draw)});
  return fields;
}

const std::vector<Field<ComplianceParams>>& compliance_fields() {
  static const auto fields = from_table(params::compliance_params());
  return fields;
}

const std::vector<Field<PhysicsParams>>& physics_fields() {
  using P = PhysicsParams;
  static const std::vector<Field<P>> fields = with(
      from_table(params::physics_params()), "step_ns",
      {integer<P, std::uint64_t>("seed", &P::seed, 0, std::numeric_limits<std::uint64_t>::max())});
  static const std::vector<Field<P>> all = [] {
    std::vector<Field<P>> out = fields;
    out.push_back(section("geometry_tolerance", &P::geometry_tolerance, &tolerance_fields));
    out.push_back(draw("geometry_draw", &P::geometry_draw));
    out.push_back(section("joint_clearance", &P::joint_clearance, &clearance_fields));
    out.push_back(section("compliance", &P::compliance, &compliance_fields));
    return out;
  }();
  return all;
}

const std::vector<Field<PayloadParams>>& payload_fields() {
  using P = PayloadParams;
  static const std::vector<Field<P>> fields =
      with(from_table(params::payload_params()), "gravity_m_s2",
           {list<P, Eigen::Vector3d, 3>(params::kComUpper, &P::com_upper_m),
            list<P, Eigen::Vector3d, 3>(params::kInertiaCom, &P::inertia_com_kg_m2)});
  return fields;
}

const std::vector<Field<WindParams>>& wind_fields() {
  using W = WindParams;
  static const std::vector<Field<W>> fields = [] {
    std::vector<Field<W>> out = from_table(params::wind_params());
    out.push_back(
        list<W, Eigen::Vector3d, 3>(params::kCentreOfPressure, &W::centre_of_pressure_upper_m));
    return out;
  }();
  return fields;
}

const std::vector<Field<ThermalPoint>>& thermal_point_fields() {
  static const auto fields = from_table(params::thermal_point_params());
  return fields;
}

const std::vector<Field<ThermalParams>>& thermal_fields() {
  using T = ThermalParams;
  static const std::vector<Field<T>> fields = [] {
    std::vector<Field<T>> out = from_table(params::thermal_params());
    out.push_back(
        // The points replace the profile's; each needs at_s, in order.
        {"timeline", [](const Reader& r, const YAML::Node& n, const Loc& lc, T& t) {
           if (!n.IsSequence() || n.size() > kThermalLimits.max_points) {
             r.expected(n, lc,
                        fmt::format("a list of at most {} points", kThermalLimits.max_points));
           }
           t.timeline.clear();
           for (std::size_t k = 0; k < n.size(); ++k) {
             const YAML::Node item = n[k];
             const Loc at = lc.index(k, Reader::line_of(item, lc.line));
             if (!item.IsMap() || !item["at_s"]) r.expected(item, at, "a mapping with at_s");
             ThermalPoint point;
             for (const auto& e : r.mapping(item, at, keys_of(thermal_point_fields()))) {
               for (const auto& f : thermal_point_fields()) {
                 if (f.key == e.key) f.read(r, e.value, e.loc, point);
               }
             }
             if (!t.timeline.empty() && point.at_s < t.timeline.back().at_s) {
               r.fail(at, fmt::format("expected at_s >= {} (the point before), got {}",
                                      t.timeline.back().at_s, point.at_s));
             }
             t.timeline.push_back(point);
           }
         }});
    return out;
  }();
  return fields;
}

// A number that may be absent (std::nullopt unless given).
Field<SiteParams> optional_num(const params::ListParam& p,
                               std::optional<double> SiteParams::*member) {
  return {p.key, [=](const Reader& r, const YAML::Node& n, const Loc& l, SiteParams& t) {
            t.*member = r.number_within(n, l, p.range.min, p.range.max);
          }};
}

const std::vector<Field<SiteParams>>& site_fields() {
  using S = SiteParams;
  static const std::vector<Field<S>> fields = [] {
    std::vector<Field<S>> out = with(from_table(params::site_params()), "heading_tolerance_deg",
                                     {optional_num(params::kLatitude, &S::latitude_deg),
                                      optional_num(params::kLongitude, &S::longitude_deg),
                                      optional_num(params::kHeight, &S::height_m)});
    out.push_back(draw("site_draw", &S::site_draw));
    return out;
  }();
  return fields;
}

// Reads the fields of a mapping into `target`; returns the entry of `legs_key` if present.
template <class T>
std::optional<Reader::Entry> read_fields(const Reader& r, const YAML::Node& node, const Loc& loc,
                                         const std::vector<Field<T>>& fields, T& target,
                                         std::string_view legs_key = {}) {
  std::optional<Reader::Entry> legs;
  const auto keys = legs_key.empty() ? keys_of(fields) : keys_of(fields, {legs_key});
  for (const auto& e : r.mapping(node, loc, keys)) {
    if (!legs_key.empty() && e.key == legs_key) {
      legs = e;
      continue;
    }
    for (const auto& f : fields) {
      if (f.key == e.key) f.read(r, e.value, e.loc, target);
    }
  }
  return legs;
}

// A section with fields for all three legs and per-leg overrides under `legs`.
template <class T>
void read_per_leg(const Reader& r, const YAML::Node& node, const Loc& loc,
                  const std::vector<Field<T>>& fields, std::array<T, 3>& targets) {
  // The section's own fields apply to all three; read them once per leg.
  std::optional<Reader::Entry> legs;
  for (T& t : targets) legs = read_fields(r, node, loc, fields, t, "legs");
  if (!legs || legs->value.IsNull()) return;
  if (!legs->value.IsSequence() || legs->value.size() != 3) {
    r.expected(legs->value, legs->loc, "a list of exactly 3 entries (legs 1, 2, 3)");
  }
  for (std::size_t i = 0; i < 3; ++i) {
    const YAML::Node item = legs->value[i];
    read_fields(r, item, legs->loc.index(i, Reader::line_of(item, legs->loc.line)), fields,
                targets[i]);
  }
}

void read_sensors(const Reader& r, const YAML::Node& node, const Loc& loc, SensorParams& s) {
  const std::vector<Field<SensorParams>> fields = {
      {"upper_encoder",
       [](const Reader& rr, const YAML::Node& n, const Loc& l, SensorParams& p) {
         read_per_leg(rr, n, l, upper_encoder_fields(), p.upper);
       }},
      {"motor_encoder",
       [](const Reader& rr, const YAML::Node& n, const Loc& l, SensorParams& p) {
         read_per_leg(rr, n, l, motor_encoder_fields(), p.motor);
       }},
      num("upper_zero_tolerance_rad", &SensorParams::upper_zero_tolerance_rad, 0.0, 0.1),
      num("homing_tolerance_joint_rad", &SensorParams::homing_tolerance_joint_rad, 0.0, 0.1),
      draw("zero_offset_draw", &SensorParams::zero_offset_draw),
      flag("draw_encoder_phases", &SensorParams::draw_encoder_phases),
      num("mounting_offset_tolerance_m", &SensorParams::mounting_offset_tolerance_m, 0.0, 1e-3),
      num("mounting_tilt_tolerance_rad", &SensorParams::mounting_tilt_tolerance_rad, 0.0, 0.1),
      draw("mounting_draw", &SensorParams::mounting_draw),
  };
  read_fields(r, node, loc, fields, s);
}

void read_loads(const Reader& r, const YAML::Node& node, const Loc& loc, LoadParams& l) {
  const std::vector<Field<LoadParams>> fields = {
      {"payload", [](const Reader& rr, const YAML::Node& n, const Loc& lc,
                     LoadParams& p) { read_fields(rr, n, lc, payload_fields(), p.payload); }},
      {"wind", [](const Reader& rr, const YAML::Node& n, const Loc& lc,
                  LoadParams& p) { read_fields(rr, n, lc, wind_fields(), p.wind); }},
      {"thermal", [](const Reader& rr, const YAML::Node& n, const Loc& lc,
                     LoadParams& p) { read_fields(rr, n, lc, thermal_fields(), p.thermal); }},
  };
  read_fields(r, node, loc, fields, l);
}

PlantParams read_plant_model(const YAML::Node& config, std::string_view source_name,
                             std::initializer_list<std::string_view> other_keys) {
  const Reader r{std::string(source_name)};
  const Loc root{Reader::line_of(config, 1), ""};
  std::vector<std::string_view> allowed(kPlantModelKeys.begin(), kPlantModelKeys.end());
  allowed.insert(allowed.end(), other_keys.begin(), other_keys.end());
  const auto entries = r.mapping(config, root, allowed);

  // The profile first, wherever it is written: the other sections override it.
  PlantParams params = profile("typical");
  for (const auto& e : entries) {
    if (e.key != "profile") continue;
    if (!e.value.IsScalar()) r.expected(e.value, e.loc, "a profile name");
    const std::string name = e.value.Scalar();
    bool known = false;
    for (const auto n : profile_names()) known = known || n == name;
    if (!known) {
      r.fail(e.loc,
             fmt::format("expected one of: {}, got {:?}", fmt::join(profile_names(), ", "), name));
    }
    params = profile(name);
  }
  for (const auto& e : entries) {
    if (e.key == "ideal_mount") {
      params.ideal_mount = r.boolean(e.value, e.loc);
    } else if (e.key == "physics") {
      read_fields(r, e.value, e.loc, physics_fields(), params.physics);
    } else if (e.key == "drives") {
      read_per_leg(r, e.value, e.loc, drive_fields(), params.drives);
    } else if (e.key == "sensors") {
      read_sensors(r, e.value, e.loc, params.sensors);
    } else if (e.key == "loads") {
      read_loads(r, e.value, e.loc, params.loads);
    } else if (e.key == "site") {
      read_fields(r, e.value, e.loc, site_fields(), params.site);
    }
  }
  // What the models reject beyond single-field ranges (e.g. min_joint_rad >= max_joint_rad),
  // reported at the section the field belongs to. validate() messages read "<field>: <what>"
  // with <field> starting with the section's name ("drives[0]", "physics.substeps").
  try {
    validate(params);
  } catch (const std::invalid_argument& ex) {
    const std::string_view what = ex.what();
    const std::size_t colon = what.find(": ");
    const std::string_view field = what.substr(0, colon);
    const std::string_view section = field.substr(0, field.find_first_of(".["));
    Loc at = root;
    for (const auto& e : entries) {
      if (e.key == section) at.line = e.key_line;
    }
    at.path = std::string(field);
    r.fail(at, colon == std::string_view::npos ? what : what.substr(colon + 2));
  }
  return params;
}

}  // namespace

PlantParams parse_plant_model_node(const YAML::Node& config, std::string_view source_name,
                                   std::initializer_list<std::string_view> other_keys) {
  try {
    return read_plant_model(config, source_name, other_keys);
  } catch (const config::ConfigError& e) {
    throw PlantConfigError(e.what());
  }
}

PlantModelConfig parse_plant_model_string(std::string_view yaml_text,
                                          std::string_view source_name) {
  YAML::Node root;
  try {
    root = config::load_yaml_text(std::string(yaml_text), std::string(source_name));
  } catch (const config::ConfigError& e) {
    throw PlantConfigError(e.what());
  }
  PlantModelConfig out;
  out.params = parse_plant_model_node(root, source_name, {"geometry"});
  if (root.IsMap() && root["geometry"]) {
    out.geometry = parse_geometry_node(root["geometry"], source_name, "geometry");
  }
  return out;
}

PlantModelConfig load_plant_model_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw PlantConfigError(fmt::format("{}: cannot open plant model file", path.string()));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    throw PlantConfigError(fmt::format("{}: cannot read plant model file", path.string()));
  }
  return parse_plant_model_string(text.str(), path.string());
}

}  // namespace zenith::plant
