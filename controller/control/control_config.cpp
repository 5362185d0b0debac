#include "controller/control/control_config.hpp"

#include <fmt/format.h>

#include "controller/control/control_params.hpp"

namespace zenith::ctl {
std::string validate(const ControlConfig& c) {
  if (auto error = validate(c.geometry); !error.empty()) return "geometry." + error;
  if (c.calibrated_geometry) {
    if (auto error = validate(*c.calibrated_geometry); !error.empty())
      return "calibration." + error;
  }
  // Each field's range is declared once, in its table (control_params.cpp).
  if (auto error = params::check_control_ranges(c); !error.empty()) return error;
  if (!(c.joints.min_rad < c.joints.max_rad)) {
    return fmt::format("joints.min_rad: {} must be below joints.max_rad {}", c.joints.min_rad,
                       c.joints.max_rad);
  }
  if (c.cycle_ns <= 0) return fmt::format("cycle_ns: expected > 0, got {}", c.cycle_ns);
  const double ki_dt = c.gains.ki_1_s * static_cast<double>(c.cycle_ns) * 1e-9;
  if (ki_dt >= 0.5) {
    return fmt::format("gains.ki_1_s: {} /s is unstable at a {} ns cycle (needs ki·T < 0.5)",
                       c.gains.ki_1_s, c.cycle_ns);
  }
  return {};
}

}  // namespace zenith::ctl
