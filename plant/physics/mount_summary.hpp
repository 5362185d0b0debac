// One line for the plant's start summary: how the mount is built (ideal, or as built with what was
// drawn). The site has its own line (site_draw.hpp).
#pragma once

#include <string>

#include "plant/physics/assembly_draw.hpp"
#include "plant/physics/plant_params.hpp"

namespace zenith::plant {

/// built: the parameters after apply_ideal_mount(); draw: draw_assembly(built).
std::string describe_mount(const PlantParams& built, const AssemblyDraw& draw);

}  // namespace zenith::plant
