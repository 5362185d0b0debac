// YAML reader of the plant-model config: profile + overrides, table-driven, with
// file:line:field messages (see the header).
#include "plant/physics/plant_config.hpp"

#include "tools/config/yaml_reader.hpp"

#include <fmt/format.h>

#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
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

// A number that may be absent (std::nullopt unless given).
template <class T>
Field<T> optional_num(std::string_view key, std::optional<double> T::*member, double lo,
                      double hi) {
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
              (e.key == "min_fraction" ? d.min_fraction : d.max_fraction) =
                  r.number_within(e.value, e.loc, 0.0, 10.0);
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

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kBig = 1e12;

const std::vector<Field<DriveParams>>& drive_fields() {
  using D = DriveParams;
  static const std::vector<Field<D>> fields = {
      num("gear_ratio", &D::gear_ratio, 1.0, 10000.0),
      num("motor_inertia_kg_m2", &D::motor_inertia_kg_m2, 1e-9, 1.0),
      num("joint_inertia_kg_m2", &D::joint_inertia_kg_m2, 0.0, 1e4),
      num("motor_viscous_Nm_s_rad", &D::motor_viscous_Nm_s_rad, 0.0, 1.0),
      num("motor_coulomb_Nm", &D::motor_coulomb_Nm, 0.0, 100.0),
      num("joint_viscous_Nm_s_rad", &D::joint_viscous_Nm_s_rad, 0.0, 1e4),
      num("joint_coulomb_Nm", &D::joint_coulomb_Nm, 0.0, 1e4),
      num("backlash_arcmin", &D::backlash_arcmin, 0.0, 120.0),
      num("stiffness_Nm_rad", &D::stiffness_Nm_rad, 0.0, 1e9),
      num("damping_Nm_s_rad", &D::damping_Nm_s_rad, 0.0, 1e6),
      list<D, std::array<double, 2>, 2>("transmission_error_arcsec", &D::transmission_error_arcsec,
                                        0.0, 3600.0),
      list<D, std::array<double, 2>, 2>("transmission_error_phase_rad",
                                        &D::transmission_error_phase_rad, -10.0, 10.0),
      num("max_motor_speed_rad_s", &D::max_motor_speed_rad_s, 1e-3, 1e4),
      num("max_acceleration_rad_s2", &D::max_acceleration_rad_s2, 1e-3, 1e5),
      num("max_motor_torque_Nm", &D::max_motor_torque_Nm, 1e-4, 1e4),
      num("quick_stop_decel_rad_s2", &D::quick_stop_decel_rad_s2, 1e-3, 1e5),
      num("min_joint_rad", &D::min_joint_rad, -3.2, 3.2),
      num("max_joint_rad", &D::max_joint_rad, -3.2, 3.2),
      num("stop_stiffness_Nm_rad", &D::stop_stiffness_Nm_rad, 1.0, 1e10),
      num("stop_damping_Nm_s_rad", &D::stop_damping_Nm_s_rad, 0.0, 1e8),
      num("brake_torque_Nm", &D::brake_torque_Nm, 0.0, 1e4),
      num("position_bandwidth_hz", &D::position_bandwidth_hz, 0.01, 1000.0),
      num("velocity_bandwidth_hz", &D::velocity_bandwidth_hz, 0.02, 5000.0),
      num("velocity_integral_ratio", &D::velocity_integral_ratio, 0.0, 1.0),
      num("velocity_filter_hz", &D::velocity_filter_hz, 1.0, 1e5),
      num("velocity_feedforward", &D::velocity_feedforward, 0.0, 1.5),
      num("torque_feedforward", &D::torque_feedforward, 0.0, 1.5),
      integer<D, std::int64_t>("nominal_sync_period_ns", &D::nominal_sync_period_ns, 1000,
                               10'000'000'000),
      num("standstill_velocity_rad_s", &D::standstill_velocity_rad_s, 1e-9, 100.0),
      integer<D, std::int64_t>("standstill_window_ns", &D::standstill_window_ns, 0, 10'000'000'000),
  };
  return fields;
}

const std::vector<Field<UpperEncoderParams>>& upper_encoder_fields() {
  using U = UpperEncoderParams;
  static const std::vector<Field<U>> fields = {
      integer<U, int>("resolution_bits", &U::resolution_bits, 12, 19),
      num("zero_offset_rad", &U::zero_offset_rad, -7.0, 7.0),
      num("noise_sigma_rad", &U::noise_sigma_rad, 0.0, 0.1),
      num("eccentricity_rad", &U::eccentricity_rad, 0.0, 0.1),
      num("eccentricity_phase_rad", &U::eccentricity_phase_rad, -10.0, 10.0),
      num("second_harmonic_rad", &U::second_harmonic_rad, 0.0, 0.1),
      num("second_harmonic_phase_rad", &U::second_harmonic_phase_rad, -10.0, 10.0),
      num("mounting_offset_m", &U::mounting_offset_m, 0.0, 1e-3),
      num("mounting_offset_phase_rad", &U::mounting_offset_phase_rad, -10.0, 10.0),
      num("mounting_tilt_rad", &U::mounting_tilt_rad, 0.0, 0.1),
      num("mounting_tilt_phase_rad", &U::mounting_tilt_phase_rad, -10.0, 10.0),
      num("coupling_radius_m", &U::coupling_radius_m, 1e-3, 1.0),
      integer<U, std::int64_t>("latency_ns", &U::latency_ns, 0, 1'000'000'000),
      integer<U, std::int64_t>("latency_jitter_ns", &U::latency_jitter_ns, 0, 1'000'000'000),
      num("clock_drift_ppm", &U::clock_drift_ppm, -10000.0, 10000.0),
  };
  return fields;
}

const std::vector<Field<MotorEncoderParams>>& motor_encoder_fields() {
  using M = MotorEncoderParams;
  static const std::vector<Field<M>> fields = {
      integer<M, std::uint32_t>("counts_per_rev", &M::counts_per_rev, 4, 1u << 30),
      num("zero_offset_motor_rad", &M::zero_offset_motor_rad, -1e6, 1e6),
  };
  return fields;
}

const std::vector<Field<GeometryTolerances>>& tolerance_fields() {
  using G = GeometryTolerances;
  static const std::vector<Field<G>> fields = {
      num("hinge_position_m", &G::hinge_position_m, 0.0, 0.01),
      num("hinge_radius_m", &G::hinge_radius_m, 0.0, 0.01),
      num("axis_tilt_rad", &G::axis_tilt_rad, 0.0, 0.05),
      num("link_length_m", &G::link_length_m, 0.0, 0.01),
      num("boresight_offset_rad", &G::boresight_offset_rad, 0.0, 0.1),
  };
  return fields;
}

const std::vector<Field<JointClearanceParams>>& clearance_fields() {
  using C = JointClearanceParams;
  static const std::vector<Field<C>> fields = {
      list<C, std::array<double, 3>, 3>("radial_m", &C::radial_m, 0.0, 1e-3),
      num("tolerance_m", &C::tolerance_m, 0.0, 1e-3),
      draw("draw", &C::draw),
      num("contact_force_N", &C::contact_force_N, 1e-3, 1e3),
  };
  return fields;
}

const std::vector<Field<ComplianceParams>>& compliance_fields() {
  using C = ComplianceParams;
  static const std::vector<Field<C>> fields = {
      num("link_bending_m_per_N", &C::link_bending_m_per_N, 0.0, 1e-3),
      num("link_axial_m_per_N", &C::link_axial_m_per_N, 0.0, 1e-3),
      num("reflector_rad_per_Nm", &C::reflector_rad_per_Nm, 0.0, 1e-2),
  };
  return fields;
}

const std::vector<Field<PhysicsParams>>& physics_fields() {
  using P = PhysicsParams;
  static const std::vector<Field<P>> fields = {
      integer<P, std::uint64_t>("seed", &P::seed, 0, std::numeric_limits<std::uint64_t>::max()),
      integer<P, std::int64_t>("step_ns", &P::step_ns, 1000, 100'000'000),
      integer<P, int>("substeps", &P::substeps, 1, 64),
      integer<P, int>("kinematics_every_steps", &P::kinematics_every_steps, 1, 1000),
      num("linearisation_limit_rad", &P::linearisation_limit_rad, 1e-9, 0.1),
      num("initial_joint_rad", &P::initial_joint_rad, -3.1, 3.1),
      {"geometry_tolerance",
       [](const Reader& r, const YAML::Node& n, const Loc& l, P& p) {
         const auto& tolerances = tolerance_fields();
         for (const auto& e : r.mapping(n, l, keys_of(tolerances))) {
           for (const auto& f : tolerances) {
             if (f.key == e.key) f.read(r, e.value, e.loc, p.geometry_tolerance);
           }
         }
       }},
      draw("geometry_draw", &P::geometry_draw),
      section("joint_clearance", &P::joint_clearance, &clearance_fields),
      section("compliance", &P::compliance, &compliance_fields),
  };
  return fields;
}

const std::vector<Field<PayloadParams>>& payload_fields() {
  using P = PayloadParams;
  static const std::vector<Field<P>> fields = {
      num("mass_kg", &P::mass_kg, 0.0, 1e4),
      list<P, Eigen::Vector3d, 3>("com_upper_m", &P::com_upper_m, -10.0, 10.0),
      list<P, Eigen::Vector3d, 3>("inertia_com_kg_m2", &P::inertia_com_kg_m2, 0.0, 1e4),
      num("gravity_m_s2", &P::gravity_m_s2, 0.0, 100.0),
  };
  return fields;
}

const std::vector<Field<WindParams>>& wind_fields() {
  using W = WindParams;
  static const std::vector<Field<W>> fields = {
      num("mean_speed_m_s", &W::mean_speed_m_s, 0.0, 60.0),
      num("direction_rad", &W::direction_rad, -10.0, 10.0),
      num("surface_drag_coefficient", &W::surface_drag_coefficient, 0.0, 0.1),
      num("length_scale_m", &W::length_scale_m, 1.0, 1e5),
      num("air_density_kg_m3", &W::air_density_kg_m3, 0.0, 10.0),
      num("force_coefficient", &W::force_coefficient, 0.0, 10.0),
      num("area_m2", &W::area_m2, 0.0, 1000.0),
      list<W, Eigen::Vector3d, 3>("centre_of_pressure_upper_m", &W::centre_of_pressure_upper_m,
                                  -10.0, 10.0),
  };
  return fields;
}

const std::vector<Field<ThermalPoint>>& thermal_point_fields() {
  using T = ThermalPoint;
  const ThermalLimits& l = kThermalLimits;
  static const std::vector<Field<T>> fields = {
      num("at_s", &T::at_s, 0.0, 1e7),
      num("uniform_c", &T::uniform_c, l.min_c, l.max_c),
      num("gradient_c", &T::gradient_c, 0.0, l.max_gradient_c),
      num("gradient_azimuth_deg", &T::gradient_azimuth_deg, -360.0, 360.0),
  };
  return fields;
}

const std::vector<Field<ThermalParams>>& thermal_fields() {
  using T = ThermalParams;
  const ThermalLimits& l = kThermalLimits;
  static const std::vector<Field<T>> fields = {
      num("reference_c", &T::reference_c, l.min_c, l.max_c),
      num("link_expansion_per_k", &T::link_expansion_per_k, 0.0, l.max_expansion_per_k),
      num("platform_expansion_per_k", &T::platform_expansion_per_k, 0.0, l.max_expansion_per_k),
      integer<T, std::int64_t>("update_period_ns", &T::update_period_ns, l.min_update_period_ns,
                               l.max_update_period_ns),
      // The points replace the profile's; each needs at_s, in order.
      {"timeline",
       [](const Reader& r, const YAML::Node& n, const Loc& lc, T& t) {
         if (!n.IsSequence() || n.size() > kThermalLimits.max_points) {
           r.expected(n, lc, fmt::format("a list of at most {} points", kThermalLimits.max_points));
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
       }},
  };
  return fields;
}

const std::vector<Field<SiteParams>>& site_fields() {
  using S = SiteParams;
  const SiteLimits& l = kSiteLimits;
  static const std::vector<Field<S>> fields = {
      num("heading_deg", &S::heading_deg, -l.heading_deg, l.heading_deg),
      num("tilt_about_x_deg", &S::tilt_about_x_deg, -l.tilt_deg, l.tilt_deg),
      num("tilt_about_y_deg", &S::tilt_about_y_deg, -l.tilt_deg, l.tilt_deg),
      optional_num("latitude_deg", &S::latitude_deg, -90.0, 90.0),
      optional_num("longitude_deg", &S::longitude_deg, -180.0, 180.0),
      optional_num("height_m", &S::height_m, l.min_height_m, l.max_height_m),
      num("heading_tolerance_deg", &S::heading_tolerance_deg, 0.0, l.heading_tolerance_deg),
      num("levelling_tolerance_deg", &S::levelling_tolerance_deg, 0.0, l.levelling_tolerance_deg),
      draw("site_draw", &S::site_draw),
  };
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
