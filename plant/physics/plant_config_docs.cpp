#include "plant/physics/plant_config_docs.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "plant/physics/plant_param_tables.hpp"
#include "tools/config/param_docs.hpp"

namespace zenith::plant {
namespace {

using config::params::DocRow;
using params::append_rows;
using params::ListParam;
using params::Unit;

std::string number_text(double v) { return config::params::written_text(Unit::kNone, v); }

template <class List>
DocRow list_row(std::string_view prefix, const ListParam& p, const List& values, int n) {
  std::string text = "[";
  for (int k = 0; k < n; ++k) text += (k ? ", " : "") + number_text(values[k]);
  return {fmt::format("{}{}", prefix, p.key),
          fmt::format("{} numbers, each {}", n,
                      config::params::unit_range_text(Unit::kNone, p.range, p.unit)),
          text + "]", p.meaning};
}

DocRow optional_row(const ListParam& p, const std::optional<double>& v) {
  return {std::string(p.key), config::params::unit_range_text(Unit::kNone, p.range, p.unit),
          v ? number_text(*v) : "absent", p.meaning};
}

DocRow draw_row(std::string_view key, const ToleranceDraw& d) {
  return {std::string(key),
          fmt::format("`{{min_fraction, max_fraction}}`, each {}",
                      config::params::unit_range_text(Unit::kNone, params::kDrawFraction)),
          fmt::format("{{{}, {}}}", number_text(d.min_fraction), number_text(d.max_fraction)),
          "errors drawn within these fractions of their tolerance"};
}

DocRow legs_row(std::string_view prefix) {
  return {fmt::format("{}legs", prefix), "a list of exactly 3 mappings (legs 1, 2, 3)", "",
          "per-leg values of the keys above"};
}

// Appends the rows of `table` in `s`, with `extra` inserted before the key `before`.
template <class S>
void append_with(std::vector<DocRow>& rows, std::span<const params::Param<S>> table, const S& s,
                 std::string_view prefix, std::string_view before, std::vector<DocRow> extra) {
  std::vector<DocRow> own;
  append_rows(own, table, s, prefix);
  const std::string at = fmt::format("{}{}", prefix, before);
  for (DocRow& row : own) {
    if (row.key == at) rows.insert(rows.end(), extra.begin(), extra.end());
    rows.push_back(std::move(row));
  }
}

std::vector<DocRow> physics_rows(const PhysicsParams& p) {
  std::vector<DocRow> rows;
  append_with(rows, params::physics_params(), p, "", "step_ns",
              {{"seed", "0..2^64 − 1", fmt::format("{}", p.seed),
                "every random draw of the plant derives from it"}});
  append_rows(rows, params::tolerance_params(), p.geometry_tolerance, "geometry_tolerance.");
  rows.push_back(draw_row("geometry_draw", p.geometry_draw));
  const JointClearanceParams& c = p.joint_clearance;
  append_with(rows, params::clearance_params(), c, "joint_clearance.", "tolerance_m",
              {list_row("joint_clearance.", params::kClearanceRadial, c.radial_m, 3)});
  rows.insert(rows.end() - 1, draw_row("joint_clearance.draw", c.draw));
  append_rows(rows, params::compliance_params(), p.compliance, "compliance.");
  return rows;
}

std::vector<DocRow> drive_rows(const DriveParams& d) {
  std::vector<DocRow> rows;
  append_with(rows, params::drive_params(), d, "", "max_motor_speed_rad_s",
              {list_row("", params::kTransmissionErrorArcsec, d.transmission_error_arcsec, 2),
               list_row("", params::kTransmissionErrorPhase, d.transmission_error_phase_rad, 2)});
  rows.push_back(legs_row(""));
  return rows;
}

std::vector<DocRow> sensor_rows(const SensorParams& s) {
  std::vector<DocRow> rows;
  append_rows(rows, params::upper_encoder_params(), s.upper[0], "upper_encoder.");
  rows.push_back(legs_row("upper_encoder."));
  append_rows(rows, params::motor_encoder_params(), s.motor[0], "motor_encoder.");
  rows.push_back(legs_row("motor_encoder."));
  append_with(rows, params::sensor_params(), s, "", "draw_encoder_phases",
              {draw_row("zero_offset_draw", s.zero_offset_draw)});
  rows.push_back(draw_row("mounting_draw", s.mounting_draw));
  return rows;
}

std::vector<DocRow> load_rows(const LoadParams& l) {
  std::vector<DocRow> rows;
  append_with(rows, params::payload_params(), l.payload, "payload.", "gravity_m_s2",
              {list_row("payload.", params::kComUpper, l.payload.com_upper_m, 3),
               list_row("payload.", params::kInertiaCom, l.payload.inertia_com_kg_m2, 3)});
  append_rows(rows, params::wind_params(), l.wind, "wind.");
  rows.push_back(
      list_row("wind.", params::kCentreOfPressure, l.wind.centre_of_pressure_upper_m, 3));
  append_rows(rows, params::thermal_params(), l.thermal, "thermal.");
  rows.push_back({"thermal.timeline",
                  fmt::format("a list of at most {} points", kThermalLimits.max_points),
                  fmt::format("{} point(s)", l.thermal.timeline.size()),
                  "replaces the profile's points; each needs at_s"});
  append_rows(rows, params::thermal_point_params(),
              l.thermal.timeline.empty() ? ThermalPoint{} : l.thermal.timeline.front(),
              "thermal.timeline[].");
  return rows;
}

std::vector<DocRow> site_rows(const SiteParams& s) {
  std::vector<DocRow> rows;
  append_with(rows, params::site_params(), s, "", "heading_tolerance_deg",
              {optional_row(params::kLatitude, s.latitude_deg),
               optional_row(params::kLongitude, s.longitude_deg),
               optional_row(params::kHeight, s.height_m)});
  rows.push_back(draw_row("site_draw", s.site_draw));
  return rows;
}

}  // namespace

std::vector<DocRow> plant_rows(std::string_view section, const PlantParams& p) {
  if (section == "physics") return physics_rows(p.physics);
  if (section == "drives") return drive_rows(p.drives[0]);
  if (section == "sensors") return sensor_rows(p.sensors);
  if (section == "loads") return load_rows(p.loads);
  if (section == "site") return site_rows(p.site);
  throw std::invalid_argument(fmt::format("no parameter table for plant section {:?}", section));
}

std::string generated_plant_docs(std::string_view docs_text) {
  const PlantParams typical = profile("typical");
  std::string text(docs_text);
  for (const std::string_view section : kDocumentedSections) {
    const std::string name = fmt::format("plant {}", section);
    text = config::params::replace_between(
        text, config::params::markdown_begin(name), config::params::markdown_end(name),
        config::params::docs_table(plant_rows(section, typical)));
  }
  return text;
}

}  // namespace zenith::plant
