#include "controller/kinematics/mount_geometry.hpp"

#include <fmt/format.h>
#include <cmath>

namespace zenith::ctl {
namespace {
std::string check_positive(const char* field, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    return fmt::format("{}: expected a positive finite length in metres, got {}", field, value);
  }
  return {};
}
}  // namespace

std::string validate(const MountGeometry& g) {
  for (const auto& [field, value] :
       {std::pair{"hinge_radius_m", g.hinge_radius_m}, std::pair{"link_length_m", g.link_length_m},
        std::pair{"platform_separation_m", g.platform_separation_m}}) {
    if (auto error = check_positive(field, value); !error.empty()) return error;
  }
  if (g.platform_separation_m >= 2.0 * g.link_length_m) {
    return fmt::format(
        "platform_separation_m: {} m cannot be reached with links of {} m (needs H < 2L)",
        g.platform_separation_m, g.link_length_m);
  }
  return {};
}

}  // namespace zenith::ctl
