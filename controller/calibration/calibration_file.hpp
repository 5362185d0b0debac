// calibration.yaml: the fitted pointing model, as zenith-calibrate writes it and zenith-acu
// reads it (docs/calibration.md has an example). Absolute values, so that the file does not
// depend on how the fit parameterised them:
//   version: 1
//   mount: {hinge_radius_m, link_length_m, platform_separation_m}   # the nominal it belongs to
//   alignment: {heading_deg, tilt_about_x_deg, tilt_about_y_deg}
//   boresight_offset_rad: [ox, oy]
//   legs: [{lower_hinge_m: [x, y, z], lower_axis: [x, y, z], lower_link_m, upper_hinge_m,
//           upper_axis, upper_link_m, beta_zero_offset_rad} × 3]
//   fit: {sightings, rms_before_deg, rms_after_deg, identified, unidentified: [...]}
// Reading refuses, naming file, line and field: another version; a mount whose nominal
// dimensions are not the controller's; a leg further from that nominal than any assembly is
// (5 mm, 2°, 1° of encoder zero); an unusable model.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "controller/calibration/pointing_model.hpp"

namespace zenith::ctl::calibration {

inline constexpr int kCalibrationVersion = 1;

/// How the model was fitted: for the log and the reader, not used by the controller.
struct FitSummary {
  int sightings = 0;
  double rms_before_deg = 0.0;
  double rms_after_deg = 0.0;
  int identified = 0;                     ///< combinations fitted
  std::vector<std::string> unidentified;  ///< the others, described
};

struct Calibration {
  MountGeometry mount;
  PointingModel model;
  FitSummary fit;
};

/// The file's text.
std::string format_calibration(const Calibration& calibration);

/// Reads `path` for a controller whose nominal geometry is `controller_mount`. Throws
/// config::ConfigError ("calibration.yaml:4: mount.link_length_m: ...").
Calibration read_calibration(const std::filesystem::path& path,
                             const MountGeometry& controller_mount);
/// The same from text, messages naming `source_name`.
Calibration parse_calibration(const std::string& text, const std::string& source_name,
                              const MountGeometry& controller_mount);

/// One line for a log: what the controller uses.
std::string describe(const Calibration& calibration);

}  // namespace zenith::ctl::calibration
