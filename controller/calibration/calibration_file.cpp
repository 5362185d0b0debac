#include "controller/calibration/calibration_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "controller/kinematics/leg_geometry.hpp"
#include "tools/config/yaml_reader.hpp"

namespace zenith::ctl::calibration {
namespace {

using config::Loc;
using config::YamlReader;

// How far an assembled mount can be from its nominal: beyond, the file is another mount's.
constexpr double kMaxHingeShift_m = 5e-3;
constexpr double kMaxLinkChange_m = 5e-3;
constexpr double kMaxAxisTurn_rad = deg_to_rad(2.0);
constexpr double kMaxZeroOffset_rad = deg_to_rad(1.0);

std::string vec(const Vec3& v) {
  return fmt::format("[{:.12g}, {:.12g}, {:.12g}]", v.x(), v.y(), v.z());
}

Vec3 read_vec3(const YamlReader& r, const YAML::Node& node, const Loc& loc) {
  const std::vector<double> v = r.numbers(node, loc, 3);
  return Vec3(v[0], v[1], v[2]);
}

void check_near(const YamlReader& r, const Loc& loc, double distance, double limit,
                std::string_view what) {
  if (!(distance <= limit)) {
    r.fail(loc, fmt::format("{} from the nominal mount is {:.6g}, more than any assembly of this "
                            "mount ({:.6g}): a calibration of another mount?",
                            what, distance, limit));
  }
}

FullLeg read_leg(const YamlReader& r, const YAML::Node& node, const Loc& loc,
                 const FullLeg& nominal) {
  FullLeg leg = nominal;
  for (const auto& e : r.mapping(node, loc,
                                 {"lower_hinge_m", "lower_axis", "lower_link_m", "upper_hinge_m",
                                  "upper_axis", "upper_link_m", "beta_zero_offset_rad"})) {
    if (e.key == "lower_hinge_m" || e.key == "upper_hinge_m") {
      const Vec3 p = read_vec3(r, e.value, e.loc);
      const Vec3& n = e.key == "lower_hinge_m" ? nominal.lower_hinge_m : nominal.upper_hinge_m;
      check_near(r, e.loc, (p - n).norm(), kMaxHingeShift_m, "its distance (m)");
      (e.key == "lower_hinge_m" ? leg.lower_hinge_m : leg.upper_hinge_m) = p;
    } else if (e.key == "lower_axis" || e.key == "upper_axis") {
      const Vec3 a = read_vec3(r, e.value, e.loc);
      const Vec3& n = e.key == "lower_axis" ? nominal.lower_axis : nominal.upper_axis;
      if (!(a.norm() > 1e-9)) r.fail(e.loc, "expected a direction, got a zero vector");
      check_near(r, e.loc, std::acos(std::clamp(a.normalized().dot(n), -1.0, 1.0)),
                 kMaxAxisTurn_rad, "its angle (rad)");
      (e.key == "lower_axis" ? leg.lower_axis : leg.upper_axis) = a.normalized();
    } else if (e.key == "lower_link_m" || e.key == "upper_link_m") {
      const double l = r.number(e.value, e.loc);
      const double n = e.key == "lower_link_m" ? nominal.lower_link_m : nominal.upper_link_m;
      check_near(r, e.loc, std::abs(l - n), kMaxLinkChange_m, "its change (m)");
      (e.key == "lower_link_m" ? leg.lower_link_m : leg.upper_link_m) = l;
    } else {
      leg.beta_zero_offset_rad =
          r.number_within(e.value, e.loc, -kMaxZeroOffset_rad, kMaxZeroOffset_rad);
    }
  }
  return leg;
}

void read_mount(const YamlReader& r, const YAML::Node& node, const Loc& loc,
                const MountGeometry& controller_mount, MountGeometry& out) {
  for (const auto& e :
       r.mapping(node, loc, {"hinge_radius_m", "link_length_m", "platform_separation_m"})) {
    const double v = r.number(e.value, e.loc);
    const double mine = e.key == "hinge_radius_m"  ? controller_mount.hinge_radius_m
                        : e.key == "link_length_m" ? controller_mount.link_length_m
                                                   : controller_mount.platform_separation_m;
    if (std::abs(v - mine) > 1e-9 * std::max(1.0, std::abs(mine))) {
      r.fail(e.loc, fmt::format("this calibration is of a mount with {} m, the controller's "
                                "control.geometry has {} m",
                                v, mine));
    }
    (e.key == "hinge_radius_m"  ? out.hinge_radius_m
     : e.key == "link_length_m" ? out.link_length_m
                                : out.platform_separation_m) = v;
  }
}

void read_fit(const YamlReader& r, const YAML::Node& node, const Loc& loc, FitSummary& fit) {
  for (const auto& e :
       r.mapping(node, loc,
                 {"sightings", "rms_before_deg", "rms_after_deg", "identified", "unidentified"})) {
    if (e.key == "sightings")
      fit.sightings = static_cast<int>(r.integer(e.value, e.loc, 0, 1 << 30));
    if (e.key == "rms_before_deg") fit.rms_before_deg = r.number_in(e.value, e.loc, 0.0, 180.0);
    if (e.key == "rms_after_deg") fit.rms_after_deg = r.number_in(e.value, e.loc, 0.0, 180.0);
    if (e.key == "identified")
      fit.identified = static_cast<int>(r.integer(e.value, e.loc, 0, kParameterCount));
    if (e.key == "unidentified") {
      for (const auto& item : r.list(e.value, e.loc))
        fit.unidentified.push_back(r.string(item.value, item.loc));
    }
  }
}

}  // namespace

std::string format_calibration(const Calibration& c) {
  const MountAlignment& a = c.model.alignment;
  std::string out = fmt::format(
      "# The mount as built, fitted by zenith-calibrate from {} sightings (docs/calibration.md).\n"
      "version: {}\n"
      "mount: {{hinge_radius_m: {:.12g}, link_length_m: {:.12g}, platform_separation_m: {:.12g}}}\n"
      "alignment: {{heading_deg: {:.12g}, tilt_about_x_deg: {:.12g}, tilt_about_y_deg: {:.12g}}}\n"
      "boresight_offset_rad: [{:.12g}, {:.12g}]\n"
      "legs:\n",
      c.fit.sightings, kCalibrationVersion, c.mount.hinge_radius_m, c.mount.link_length_m,
      c.mount.platform_separation_m, rad_to_deg(a.heading_rad), rad_to_deg(a.tilt_about_x_rad),
      rad_to_deg(a.tilt_about_y_rad), c.model.geometry.boresight_offset_rad.x(),
      c.model.geometry.boresight_offset_rad.y());
  for (const FullLeg& leg : c.model.geometry.legs) {
    out += fmt::format(
        "  - {{lower_hinge_m: {}, lower_axis: {}, lower_link_m: {:.12g},\n"
        "     upper_hinge_m: {}, upper_axis: {}, upper_link_m: {:.12g},\n"
        "     beta_zero_offset_rad: {:.12g}}}\n",
        vec(leg.lower_hinge_m), vec(leg.lower_axis), leg.lower_link_m, vec(leg.upper_hinge_m),
        vec(leg.upper_axis), leg.upper_link_m, leg.beta_zero_offset_rad);
  }
  out += fmt::format(
      "fit: {{sightings: {}, rms_before_deg: {:.6g}, rms_after_deg: {:.6g}, identified: {}",
      c.fit.sightings, c.fit.rms_before_deg, c.fit.rms_after_deg, c.fit.identified);
  if (c.fit.unidentified.empty()) return out + "}\n";
  out += ",\n     unidentified: [";
  for (std::size_t k = 0; k < c.fit.unidentified.size(); ++k) {
    out += fmt::format("{}\"{}\"", k == 0 ? "" : ",\n                    ", c.fit.unidentified[k]);
  }
  return out + "]}\n";
}

static Calibration parse_root(const YAML::Node& root, const std::string& source_name,
                              const MountGeometry& controller_mount) {
  const YamlReader r(source_name);
  const Loc top{1, ""};
  Calibration c;
  c.mount = controller_mount;
  c.model = nominal_model(controller_mount);
  bool version_seen = false;
  const auto entries = r.mapping(
      root, top, {"version", "mount", "alignment", "boresight_offset_rad", "legs", "fit"});
  for (const auto& e : entries) {
    if (e.key != "version") continue;
    const std::int64_t v = r.integer(e.value, e.loc, 0, 1 << 30);
    if (v != kCalibrationVersion) {
      r.fail(e.loc,
             fmt::format("this controller reads calibration version {}, the file is version {}",
                         kCalibrationVersion, v));
    }
    version_seen = true;
  }
  if (!version_seen) r.fail(top, "expected a `version: 1` line: is this a calibration file?");
  for (const auto& e : entries) {
    if (e.key == "mount") read_mount(r, e.value, e.loc, controller_mount, c.mount);
  }
  for (const auto& e : entries) {
    if (e.key == "alignment") {
      MountAlignment& a = c.model.alignment;
      for (const auto& f :
           r.mapping(e.value, e.loc, {"heading_deg", "tilt_about_x_deg", "tilt_about_y_deg"})) {
        const double deg = f.key == "heading_deg" ? r.number_within(f.value, f.loc, -360.0, 360.0)
                                                  : r.number_within(f.value, f.loc, -10.0, 10.0);
        (f.key == "heading_deg"        ? a.heading_rad
         : f.key == "tilt_about_x_deg" ? a.tilt_about_x_rad
                                       : a.tilt_about_y_rad) = deg_to_rad(deg);
      }
    } else if (e.key == "boresight_offset_rad") {
      const std::vector<double> v = r.numbers(e.value, e.loc, 2);
      for (int k = 0; k < 2; ++k) {
        if (!(std::abs(v[k]) <= 0.1))
          r.fail(e.loc, fmt::format("expected offsets within ±0.1 rad, got {}", v[k]));
      }
      c.model.geometry.boresight_offset_rad = Vec2(v[0], v[1]);
    } else if (e.key == "legs") {
      const auto legs = r.list(e.value, e.loc);
      if (legs.size() != 3) r.expected(e.value, e.loc, "a list of exactly 3 legs");
      const FullGeometryParams nominal = nominal_full_geometry(controller_mount);
      for (std::size_t i = 0; i < 3; ++i) {
        c.model.geometry.legs[i] = read_leg(r, legs[i].value, legs[i].loc, nominal.legs[i]);
      }
    } else if (e.key == "fit") {
      read_fit(r, e.value, e.loc, c.fit);
    }
  }
  if (std::string problem = validate(c.model.geometry); !problem.empty()) r.fail(top, problem);
  return c;
}

Calibration parse_calibration(const std::string& text, const std::string& source_name,
                              const MountGeometry& controller_mount) {
  return parse_root(config::load_yaml_text(text, source_name), source_name, controller_mount);
}

Calibration read_calibration(const std::filesystem::path& path,
                             const MountGeometry& controller_mount) {
  return parse_root(config::load_yaml_file(path), path.string(), controller_mount);
}

std::string describe(const Calibration& c) {
  const MountAlignment& a = c.model.alignment;
  double hinge_max_m = 0.0;
  const FullGeometryParams nominal = nominal_full_geometry(c.mount);
  for (int i = 0; i < 3; ++i) {
    hinge_max_m =
        std::max({hinge_max_m,
                  (c.model.geometry.legs[i].lower_hinge_m - nominal.legs[i].lower_hinge_m).norm(),
                  (c.model.geometry.legs[i].upper_hinge_m - nominal.legs[i].upper_hinge_m).norm()});
  }
  return fmt::format(
      "heading {:.4f}°, levelling {:.4f}° {:.4f}°, reflector {:.4f}° {:.4f}°, encoder zeros "
      "{:.4f}° {:.4f}° {:.4f}°, hinges up to {:.3f} mm off; fitted from {} sightings, {} "
      "combinations, {:.4f}° → {:.4f}° RMS",
      rad_to_deg(a.heading_rad), rad_to_deg(a.tilt_about_x_rad), rad_to_deg(a.tilt_about_y_rad),
      rad_to_deg(c.model.geometry.boresight_offset_rad.x()),
      rad_to_deg(c.model.geometry.boresight_offset_rad.y()),
      rad_to_deg(c.model.geometry.legs[0].beta_zero_offset_rad),
      rad_to_deg(c.model.geometry.legs[1].beta_zero_offset_rad),
      rad_to_deg(c.model.geometry.legs[2].beta_zero_offset_rad), hinge_max_m * 1e3, c.fit.sightings,
      c.fit.identified, c.fit.rms_before_deg, c.fit.rms_after_deg);
}

}  // namespace zenith::ctl::calibration
