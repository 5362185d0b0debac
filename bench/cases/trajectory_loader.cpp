#include "bench/cases/trajectory_loader.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <numbers>

#include "bench/cases/case_bounds.hpp"
#include "bench/cases/ephemeris_csv.hpp"
#include "bench/cases/input_file.hpp"

namespace zenith::bench::case_yaml {
namespace {

// The entries of a mapping {az, el}.
Fields az_el(const YamlReader& r, const Entry& e) {
  Fields f(r, e.value, e.loc, {"az", "el"});
  if (!e.value.IsMap()) r.expected(e.value, e.loc, "a mapping {az, el}");
  return f;
}

PassTrajectory parse_pass(const YamlReader& r, const Fields& f) {
  PassTrajectory p;
  if (const Entry* e = f.find("altitude_km"))
    p.altitude_km = r.number_in(e->value, e->loc, 100.0, 50000.0);
  {
    const Entry& e = f.require("max_elevation_deg");
    p.max_elevation_deg = r.number(e.value, e.loc);
    if (!(p.max_elevation_deg > 0.0 && p.max_elevation_deg <= 90.0)) {
      r.expected(e.value, e.loc, "a number in (0, 90]");
    }
  }
  const Entry* az = f.find("culmination_az_deg");
  const Entry* dir = f.find("direction");
  const Entry* heading = f.find("heading_deg");
  if ((dir != nullptr) == (heading != nullptr)) {
    r.fail(f.loc(), "give exactly one of direction (ascending|descending) and heading_deg");
  }
  if (az != nullptr) p.culmination_az_deg = azimuth(r, *az);
  if (dir != nullptr) {
    if (az == nullptr)
      r.fail(f.loc().child("culmination_az_deg", f.loc().line),
             "missing required field (with direction)");
    p.direction = r.choice(dir->value, dir->loc, {"ascending", "descending"}) == "ascending"
                      ? PassDirection::kAscending
                      : PassDirection::kDescending;
    // Motion perpendicular to the culmination azimuth, northwards when ascending.
    const double s = std::sin(p.culmination_az_deg * std::numbers::pi / 180.0);
    if (std::abs(s) < 1e-9) {
      r.fail(az->loc,
             "a pass culminating due north or south moves east-west: it is neither "
             "ascending nor descending, give heading_deg instead");
    }
    const bool left = (*p.direction == PassDirection::kAscending) == (s < 0.0);
    p.heading_deg = wrap_deg(p.culmination_az_deg + (left ? 90.0 : -90.0));
  } else {
    p.heading_deg = azimuth(r, *heading);
    if (az == nullptr) {
      p.culmination_az_deg = wrap_deg(p.heading_deg - 90.0);
    } else {
      const double d = wrap_deg(p.culmination_az_deg - p.heading_deg);
      if (std::abs(d - 90.0) > 1e-6 && std::abs(d - 270.0) > 1e-6) {
        r.fail(az->loc,
               fmt::format("the culmination azimuth must be heading_deg ± 90 ({} or {})",
                           wrap_deg(p.heading_deg - 90.0), wrap_deg(p.heading_deg + 90.0)));
      }
    }
  }
  // The model culminates to the left of its heading (azimuth heading - 90).
  const double left_az = wrap_deg(p.heading_deg - 90.0);
  const double gap = std::abs(wrap_deg(p.culmination_az_deg - left_az + 180.0) - 180.0);
  p.time_reversed = gap > 1.0;
  p.model_heading_deg = p.time_reversed ? wrap_deg(p.heading_deg + 180.0) : p.heading_deg;
  if (const Entry* e = f.find("culmination_s")) p.culmination_s = r.number(e->value, e->loc);
  return p;
}

// kind: ephemeris, a CSV table next to the case.
EphemerisTrajectory parse_ephemeris(const YamlReader& r, const Entry& t,
                                    const std::filesystem::path& dir) {
  const Fields f(r, t.value, t.loc, {"kind", "file"});
  const Entry& file = f.require("file");
  EphemerisTrajectory e;
  const std::filesystem::path relative = r.string(file.value, file.loc);
  if (relative.empty()) r.expected(file.value, file.loc, "a file name");
  e.file = relative.is_absolute() ? relative : dir / relative;
  // A FIFO or a device would hang the read: said here, with the case's line.
  struct stat st {};
  if (::stat(e.file.c_str(), &st) != 0) {
    r.fail(file.loc, fmt::format("cannot open {:?}: {}", e.file.string(), std::strerror(errno)));
  }
  if (!S_ISREG(st.st_mode)) {
    r.fail(file.loc, fmt::format("cannot open {:?}: it is {}, not a regular file", e.file.string(),
                                 file_kind(st.st_mode)));
  }
  try {
    e.points = load_ephemeris_csv(e.file);
  } catch (const ConfigError& ex) {
    throw ConfigError(
        fmt::format("{} (the ephemeris of {}:{})", ex.what(), r.source(), file.loc.line));
  }
  return e;
}

}  // namespace

Trajectory parse_trajectory(const YamlReader& r, const Entry& t, const std::filesystem::path& dir,
                            bool& culmination_given) {
  if (!t.value.IsMap()) r.expected(t.value, t.loc, "a mapping with a kind");
  const YAML::Node kind_node = t.value["kind"];
  if (!kind_node) r.fail(t.loc.child("kind", t.loc.line), "missing required field");
  const Loc kind_loc = t.loc.child("kind", YamlReader::line_of(kind_node, t.loc.line));
  const std::string kind = r.choice(
      kind_node, kind_loc, {"hold", "points", "step", "sinusoid", "scan", "pass", "ephemeris"});
  if (kind == "hold") {
    const Fields f(r, t.value, t.loc, {"kind", "az_deg", "el_deg"});
    const Entry* az = f.find("az_deg");
    const Entry* el = f.find("el_deg");
    if ((az != nullptr) != (el != nullptr)) {
      r.fail(t.loc, "give both az_deg and el_deg, or neither to hold where the antenna is");
    }
    HoldTrajectory h;
    if (az != nullptr) h.at = SiteDeg{azimuth(r, *az), elevation(r, *el)};
    return h;
  }
  if (kind == "points") {
    const Fields f(r, t.value, t.loc, {"kind", "points"});
    const Entry& list = f.require("points");
    PointsTrajectory p;
    const std::vector<Entry> items = r.list(list.value, list.loc);
    if (items.size() > kMaxTableRows) {
      r.fail(list.loc, fmt::format("{} points, more than {}: each is a command, and the "
                                   "controller takes a table of at most that many rows "
                                   "(docs/test-cases.md, \"Bounds\")",
                                   items.size(), kMaxTableRows));
    }
    for (const Entry& item : items) {
      const Fields pf(r, item.value, item.loc, {"az_deg", "el_deg", "dwell_s"});
      if (!item.value.IsMap())
        r.expected(item.value, item.loc, "a mapping {az_deg, el_deg, dwell_s}");
      p.points.push_back({{azimuth(r, pf.require("az_deg")), elevation(r, pf.require("el_deg"))},
                          positive_time(r, pf.require("dwell_s"))});
    }
    if (p.points.empty()) r.expected(list.value, list.loc, "a list of at least 1 point");
    return p;
  }
  if (kind == "step") {
    const Fields f(r, t.value, t.loc, {"kind", "from", "to", "at_s"});
    return StepTrajectory{site(r, f.require("from")), site(r, f.require("to")),
                          non_negative_time(r, f.require("at_s"))};
  }
  if (kind == "sinusoid") {
    const Fields f(r, t.value, t.loc, {"kind", "centre", "amplitude_deg", "period_s"});
    SinusoidTrajectory s;
    s.centre = site(r, f.require("centre"));
    const Fields af = az_el(r, f.require("amplitude_deg"));
    s.amplitude_az_deg = r.number_in(af.require("az").value, af.require("az").loc, 0.0, 180.0);
    s.amplitude_el_deg = r.number_in(af.require("el").value, af.require("el").loc, 0.0, 90.0);
    if (std::abs(s.centre.el_deg) + s.amplitude_el_deg > 90.0) {
      r.fail(af.require("el").loc, "centre.el_deg ± amplitude leaves [-90, 90]");
    }
    s.period_s = positive(r, f.require("period_s"));
    return s;
  }
  if (kind == "scan") {
    const Fields f(r, t.value, t.loc, {"kind", "start", "rate_deg_s", "duration_s"});
    ScanTrajectory s;
    s.start = site(r, f.require("start"));
    const Entry& rate = f.require("rate_deg_s");
    const Fields rf = az_el(r, rate);
    s.rate_az_deg_s = r.number(rf.require("az").value, rf.require("az").loc);
    s.rate_el_deg_s = r.number(rf.require("el").value, rf.require("el").loc);
    s.duration_s = positive_time(r, f.require("duration_s"));
    const double end_el = s.start.el_deg + s.rate_el_deg_s * s.duration_s;
    if (end_el < -90.0 || end_el > 90.0) {
      r.fail(rate.loc, fmt::format("the scan ends at elevation {} deg, outside [-90, 90]", end_el));
    }
    return s;
  }
  if (kind == "pass") {
    const Fields f(r, t.value, t.loc,
                   {"kind", "altitude_km", "max_elevation_deg", "culmination_az_deg", "direction",
                    "heading_deg", "culmination_s"});
    culmination_given = f.find("culmination_s") != nullptr;
    return parse_pass(r, f);
  }
  return parse_ephemeris(r, t, dir);
}

}  // namespace zenith::bench::case_yaml
