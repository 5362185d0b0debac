// The mount's line of the start summary (see the header).
#include "plant/physics/mount_summary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace zenith::plant {
namespace {

std::string fractions(const ToleranceDraw& d) {
  return fmt::format("{}..{} x tolerance", d.min_fraction, d.max_fraction);
}

// The largest |component| of each kind of drawn geometry error.
std::string largest_geometry_errors(const GeometryErrors& e) {
  double hinge = 0.0, tilt = 0.0;
  double link =
      std::max(std::abs(e.lower_hinge_radius_error_m), std::abs(e.upper_hinge_radius_error_m));
  for (const LegErrors& leg : e.legs) {
    hinge = std::max({hinge, leg.lower_hinge_offset_m.cwiseAbs().maxCoeff(),
                      leg.upper_hinge_offset_m.cwiseAbs().maxCoeff()});
    tilt = std::max({tilt, leg.lower_axis_tilt_rad.cwiseAbs().maxCoeff(),
                     leg.upper_axis_tilt_rad.cwiseAbs().maxCoeff()});
    link = std::max({link, std::abs(leg.lower_link_error_m), std::abs(leg.upper_link_error_m)});
  }
  return fmt::format(
      "largest: hinge offset {:.2e} m, link or radius {:.2e} m, axis tilt {:.2e} rad, "
      "boresight offset {:.2e} rad",
      hinge, link, tilt, e.boresight_offset_rad.cwiseAbs().maxCoeff());
}

std::string um(const std::array<double, 3>& m) {
  return fmt::format("{:.1f}/{:.1f}/{:.1f} um", m[0] * 1e6, m[1] * 1e6, m[2] * 1e6);
}

std::string thermal(const ThermalParams& t) {
  if (t.timeline.empty()) return fmt::format("at the reference {} C", t.reference_c);
  const ThermalPoint& p = t.timeline.front();
  return fmt::format("{} C at start (reference {} C, gradient {} K towards az {} deg), {} point{}",
                     p.uniform_c, t.reference_c, p.gradient_c, p.gradient_azimuth_deg,
                     t.timeline.size(), t.timeline.size() == 1 ? "" : "s");
}

}  // namespace

std::string describe_mount(const PlantParams& built, const AssemblyDraw& draw) {
  if (built.ideal_mount) {
    return fmt::format(
        "mount: ideal mount: no geometry, zero-offset, site, joint-clearance or encoder-mounting "
        "draw, rigid, at the reference {} C; drives, encoders and loads of profile {}",
        built.loads.thermal.reference_c, built.profile);
  }
  const auto& z = draw.upper_zero_offset_rad;
  const ComplianceParams& c = built.physics.compliance;
  std::array<double, 3> tilt_mrad{};
  for (std::size_t i = 0; i < 3; ++i) tilt_mrad[i] = draw.mounting_tilt_rad[i] * 1e3;
  return fmt::format(
      "mount: as built (profile {}): geometry drawn at {} ({}), zero offsets at {} (upper "
      "encoders {:+.2e}, {:+.2e}, {:+.2e} rad), joint clearance at {} ({}), encoder mounting at "
      "{} (offsets {}, tilts {:.1f}/{:.1f}/{:.1f} mrad), compliance {:.1e} m/N per link, "
      "{:.1e} rad/N m reflector, temperature {}",
      built.profile, fractions(built.physics.geometry_draw),
      largest_geometry_errors(draw.geometry_errors), fractions(built.sensors.zero_offset_draw),
      z[0] + 0.0, z[1] + 0.0, z[2] + 0.0, fractions(built.physics.joint_clearance.draw),
      um(draw.joint_clearance_m), fractions(built.sensors.mounting_draw),
      um(draw.mounting_offset_m), tilt_mrad[0], tilt_mrad[1], tilt_mrad[2], c.link_bending_m_per_N,
      c.reflector_rad_per_Nm, thermal(built.loads.thermal));
}

}  // namespace zenith::plant
