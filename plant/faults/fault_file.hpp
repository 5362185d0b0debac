// Reads the `faults:` list of a plant config. Each item:
//   - {at_s: 2.0, duration_s: 0.5, target: encoder_2, kind: dropout}
//   - {at_s: 3.0, target: drive_1, kind: drive_fault, emcy_code: 0x2310}
//   - {at_s: 60, duration_s: 120, target: receiver, kind: rain_fade, depth_db: 6, ramp_s: 20}
// at_s (>= 0) and kind are required; target is required except for wind_gust (mechanism);
// duration_s (> 0) absent = until the end of the run; the kind's parameter (fault_kind.hpp) is
// required or optional as its table says, a second one (ramp_s) always optional. Errors name file,
// line and field.
#pragma once

#include <yaml-cpp/yaml.h>

#include <vector>

#include "plant/faults/fault_timeline.hpp"
#include "tools/config/yaml_reader.hpp"

namespace zenith::plant {

std::vector<FaultSpec> parse_faults_node(const config::YamlReader& reader, const YAML::Node& node,
                                         const config::Loc& loc);

}  // namespace zenith::plant
