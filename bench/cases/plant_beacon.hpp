// `plant.beacon.from: trajectory`: the plant's tracking beacon flies the case's own target. The
// loader checks the option here; the bench writes the target, sampled (expand_trajectory), as
// the beacon's track table into plant.yaml (bench/app/process_configs.cpp).
#pragma once

#include <yaml-cpp/yaml.h>

#include "bench/cases/test_case.hpp"
#include "tools/config/yaml_reader.hpp"

namespace zenith::bench {

/// The beacon's track rows every this many seconds of case time (an ephemeris: its own rows).
inline constexpr double kBeaconTrackStepS = 1.0;

/// Reads `plant.beacon.from` when given: it must be `trajectory`, with `kind: track` and no
/// `track:` of its own, on a trajectory with a direction (not a hold where the antenna is).
/// Errors name file, line and field. True when the beacon follows the trajectory.
bool read_beacon_from(const config::YamlReader& reader, const YAML::Node& plant,
                      const config::Loc& plant_loc, const TestCase& test_case);

}  // namespace zenith::bench
