// The ideal-mount switch (PlantParams::ideal_mount, YAML `ideal_mount: true`): a perfectly built,
// assembled and sited mount with the profile's real drives, encoders and loads. What a test case
// uses for "the servo's own error".
//
// apply_ideal_mount() turns off, whatever the profile and the sections say, every error of the
// mechanism's build, assembly and site: the geometry draw, the zero-offset draws of both encoder
// kinds, the site draw, the joint-clearance draw, the upper encoders' mounting draw, the
// compliance of links and reflector, and the thermal timeline (the mount stays at its reference
// temperature: no expansion, no gradient). It keeps the drives (backlash, gear compliance,
// transmission error, friction, limits), the encoders' own errors (noise, eccentricity and its
// second harmonic with their phases, latency, quantisation) and the loads (gravity, wind). Values
// the configuration gives explicitly (the `geometry:` section's errors, `zero_offset_rad`,
// `zero_offset_motor_rad`, the encoders' `mounting_*`, the joints' `radial_m`, the site's heading
// and tilts) still apply: they are a case's known errors, not the mount's drawn ones.
#pragma once

#include "plant/physics/plant_params.hpp"

namespace zenith::plant {

/// params as the mount is built from them: unchanged unless params.ideal_mount.
PlantParams apply_ideal_mount(const PlantParams& params);

}  // namespace zenith::plant
