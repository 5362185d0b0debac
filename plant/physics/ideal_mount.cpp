// The ideal-mount switch (see the header).
#include "plant/physics/ideal_mount.hpp"

namespace zenith::plant {

PlantParams apply_ideal_mount(const PlantParams& params) {
  PlantParams out = params;
  if (!params.ideal_mount) return out;
  constexpr ToleranceDraw kNone{0.0, 0.0};
  out.physics.geometry_draw = kNone;
  out.physics.joint_clearance.draw = kNone;
  out.physics.compliance = {0.0, 0.0, 0.0};
  out.loads.thermal.timeline.clear();  // at the reference temperature: no expansion, no gradient
  out.sensors.zero_offset_draw = kNone;
  out.sensors.mounting_draw = kNone;
  out.site.site_draw = kNone;
  return out;
}

}  // namespace zenith::plant
