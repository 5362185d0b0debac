// YAML reader of the plant geometry section, with file:line:field error messages.
#include "plant/kinematics/geometry_file.hpp"

#include "plant/kinematics/geometry_param_tables.hpp"
#include "tools/config/yaml_reader.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace zenith::plant {
namespace {

using config::Loc;
using params::kMaxErrorAngle_rad;

// The shared reader (tools/config), plus fixed-size Eigen vectors. Its errors come as
// config::ConfigError; the public functions below turn them into GeometryFileError.
class Reader : public config::YamlReader {
 public:
  explicit Reader(std::string_view source) : YamlReader(std::string(source)) {}

  template <int N>
  Eigen::Matrix<double, N, 1> vector(const YAML::Node& node, const Loc& loc) const {
    const std::vector<double> values = numbers(node, loc, static_cast<std::size_t>(N));
    Eigen::Matrix<double, N, 1> v;
    for (int k = 0; k < N; ++k) v[k] = values[static_cast<std::size_t>(k)];
    return v;
  }
};

void check_root(const Reader& reader, const YAML::Node& root);

void check_angles(const Reader& r, const Eigen::Vector2d& v, const Loc& loc) {
  for (int k = 0; k < 2; ++k) {
    if (std::abs(v[k]) > kMaxErrorAngle_rad) {
      r.fail({loc.line, fmt::format("{}[{}]", loc.path, k)},
             fmt::format("expected a small angle, |value| <= {} rad, got {}", kMaxErrorAngle_rad,
                         v[k]));
    }
  }
}

// Value-checked fields whose limits depend on other fields, checked once all are read.
struct Deferred {
  std::optional<Loc> hinge_radius, link_length, separation, lower_radius_error, upper_radius_error;
  std::array<std::optional<Loc>, kNumLegs> lower_link_error, upper_link_error;
};

void parse_leg(const Reader& r, const YAML::Node& node, const Loc& loc, LegErrors& leg,
               std::optional<Loc>& lower_link_loc, std::optional<Loc>& upper_link_loc) {
  for (const auto& e : r.mapping(node, loc, params::leg_keys())) {
    if (e.key == "lower_hinge_offset_m") {
      leg.lower_hinge_offset_m = r.vector<3>(e.value, e.loc);
    } else if (e.key == "upper_hinge_offset_m") {
      leg.upper_hinge_offset_m = r.vector<3>(e.value, e.loc);
    } else if (e.key == "lower_axis_tilt_rad") {
      leg.lower_axis_tilt_rad = r.vector<2>(e.value, e.loc);
      check_angles(r, leg.lower_axis_tilt_rad, e.loc);
    } else if (e.key == "upper_axis_tilt_rad") {
      leg.upper_axis_tilt_rad = r.vector<2>(e.value, e.loc);
      check_angles(r, leg.upper_axis_tilt_rad, e.loc);
    } else if (e.key == "lower_link_error_m") {
      leg.lower_link_error_m = r.number(e.value, e.loc);
      lower_link_loc = e.loc;
    } else if (e.key == "upper_link_error_m") {
      leg.upper_link_error_m = r.number(e.value, e.loc);
      upper_link_loc = e.loc;
    }
  }
}

GeometryConfig parse_section(const Reader& r, const YAML::Node& node, const Loc& loc) {
  GeometryConfig cfg;
  Deferred deferred;
  for (const auto& e : r.mapping(node, loc, params::geometry_keys())) {
    if (e.key == "hinge_radius_m") {
      cfg.hinge_radius_m = r.number(e.value, e.loc);
      deferred.hinge_radius = e.loc;
    } else if (e.key == "link_length_m") {
      cfg.link_length_m = r.number(e.value, e.loc);
      deferred.link_length = e.loc;
    } else if (e.key == "platform_separation_m") {
      cfg.platform_separation_m = r.number(e.value, e.loc);
      deferred.separation = e.loc;
    } else if (e.key == "lower_hinge_radius_error_m") {
      cfg.errors.lower_hinge_radius_error_m = r.number(e.value, e.loc);
      deferred.lower_radius_error = e.loc;
    } else if (e.key == "upper_hinge_radius_error_m") {
      cfg.errors.upper_hinge_radius_error_m = r.number(e.value, e.loc);
      deferred.upper_radius_error = e.loc;
    } else if (e.key == "boresight_offset_rad") {
      cfg.errors.boresight_offset_rad = r.vector<2>(e.value, e.loc);
      check_angles(r, cfg.errors.boresight_offset_rad, e.loc);
    } else if (e.key == "legs") {
      if (e.value.IsNull()) continue;
      if (!e.value.IsSequence() || e.value.size() != static_cast<std::size_t>(kNumLegs)) {
        r.expected(e.value, e.loc, "a list of exactly 3 legs");
      }
      for (std::size_t i = 0; i < static_cast<std::size_t>(kNumLegs); ++i) {
        const YAML::Node leg = e.value[i];
        parse_leg(r, leg, {Reader::line_of(leg, e.loc.line), fmt::format("{}[{}]", e.loc.path, i)},
                  cfg.errors.legs[i], deferred.lower_link_error[i], deferred.upper_link_error[i]);
      }
    }
  }

  // Range checks, reported at the field that is out of range.
  const auto at = [&](const std::optional<Loc>& l, std::string_view name) {
    return l ? *l : Loc{loc.line, fmt::format("{}.{}", loc.path, name)};
  };
  // The nominal dimensions' own bounds (> 0) are the table's.
  const auto in_range = [](std::string_view key, double v) {
    for (const auto& p : params::geometry_params()) {
      if (p.key == key) return p.range.contains(v);
    }
    return false;
  };
  if (!in_range("hinge_radius_m", cfg.hinge_radius_m)) {
    r.fail(at(deferred.hinge_radius, "hinge_radius_m"),
           fmt::format("expected a positive radius, got {}", cfg.hinge_radius_m));
  }
  if (!in_range("link_length_m", cfg.link_length_m)) {
    r.fail(at(deferred.link_length, "link_length_m"),
           fmt::format("expected a positive length, got {}", cfg.link_length_m));
  }
  if (!(in_range("platform_separation_m", cfg.platform_separation_m) &&
        cfg.platform_separation_m < 2.0 * cfg.link_length_m)) {
    r.fail(at(deferred.separation, "platform_separation_m"),
           fmt::format("expected 0 < value < 2 * link_length_m = {}, got {}",
                       2.0 * cfg.link_length_m, cfg.platform_separation_m));
  }
  const auto radius_error = [&](double err, const std::optional<Loc>& l, std::string_view name) {
    if (!(cfg.hinge_radius_m + err > 0.0)) {
      r.fail(at(l, name), fmt::format("expected a value > -hinge_radius_m = {}, got {}",
                                      -cfg.hinge_radius_m, err));
    }
  };
  radius_error(cfg.errors.lower_hinge_radius_error_m, deferred.lower_radius_error,
               "lower_hinge_radius_error_m");
  radius_error(cfg.errors.upper_hinge_radius_error_m, deferred.upper_radius_error,
               "upper_hinge_radius_error_m");
  for (std::size_t i = 0; i < static_cast<std::size_t>(kNumLegs); ++i) {
    const LegErrors& leg = cfg.errors.legs[i];
    for (const auto& [err, l] : {std::pair{leg.lower_link_error_m, deferred.lower_link_error[i]},
                                 std::pair{leg.upper_link_error_m, deferred.upper_link_error[i]}}) {
      if (!(cfg.link_length_m + err > 0.0) && l) {
        r.fail(*l, fmt::format("expected a value > -link_length_m = {}, got {}", -cfg.link_length_m,
                               err));
      }
    }
  }
  // Whatever else the model rejects (e.g. an axis tilted onto the radial direction).
  try {
    (void)cfg.geometry();
  } catch (const std::invalid_argument& ex) {
    r.fail(loc, fmt::format("invalid geometry: {}", ex.what()));
  }
  return cfg;
}

}  // namespace

GeometryConfig parse_geometry_node(const YAML::Node& geometry, std::string_view source_name,
                                   std::string_view field_path) {
  try {
    const Reader reader(source_name);
    return parse_section(reader, geometry, {Reader::line_of(geometry, 0), std::string(field_path)});
  } catch (const config::ConfigError& e) {
    throw GeometryFileError(e.what());
  }
}

GeometryConfig parse_geometry_string(std::string_view yaml_text, std::string_view source_name) {
  const Reader reader(source_name);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::Exception& ex) {
    const int line = ex.mark.is_null() ? 0 : ex.mark.line + 1;
    if (line > 0) {
      throw GeometryFileError(
          fmt::format("{}:{}: YAML syntax error: {}", source_name, line, ex.msg));
    }
    throw GeometryFileError(fmt::format("{}: YAML syntax error: {}", source_name, ex.msg));
  }
  try {
    check_root(reader, root);
  } catch (const config::ConfigError& e) {
    throw GeometryFileError(e.what());
  }
  return parse_geometry_node(root["geometry"], source_name, "geometry");
}

namespace {
// The root holds exactly one key, `geometry`.
void check_root(const Reader& reader, const YAML::Node& root) {
  const Loc root_loc{Reader::line_of(root, 1), "<root>"};
  if (!root.IsMap()) reader.expected(root, root_loc, "a mapping with the key 'geometry'");
  bool found = false;
  for (auto it = root.begin(); it != root.end(); ++it) {
    const YAML::Node key = it->first;
    const int key_line = Reader::line_of(key, 1);
    if (!key.IsScalar() || key.Scalar() != "geometry") {
      reader.fail({key_line, key.IsScalar() ? key.Scalar() : std::string("<root>")},
                  "unknown key (expected one of: geometry)");
    }
    if (found) reader.fail({key_line, "geometry"}, "duplicate key");
    found = true;
  }
  if (!found) reader.fail(root_loc, "missing key 'geometry'");
}
}  // namespace

GeometryConfig load_geometry_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw GeometryFileError(fmt::format("{}: cannot open geometry file", path.string()));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    throw GeometryFileError(fmt::format("{}: cannot read geometry file", path.string()));
  }
  return parse_geometry_string(text.str(), path.string());
}

}  // namespace zenith::plant
