// Everything zenith-plant is configured with, from one YAML file (or the defaults: the typical
// profile and the default node ids). The file is flat; its keys:
//
//   profile, ideal_mount, physics, drives,     the plant model (plant/physics/plant_config.hpp)
//   sensors, loads
//   site:                                      where the mount stands (SiteParams, same parser)
//   geometry:                                  the mechanism (plant/kinematics/geometry_file.hpp)
//   nodes: {drives: [1, 2, 3], encoders: [0x11, 0x12, 0x13], receiver: 0x21}   CANopen node ids
//   antenna:, beacon:, receiver:               the tracking receiver and its RF model
//                                              (plant/rf/, docs/plant-rf.md); absent: none
//   canopen: {...}                             power-on values of the slaves' objects
//   truth: {rate_hz: ...}                      ground truth over DDS
//                    (their keys, ranges and defaults: setup_param_tables.cpp, docs/plant.md)
//   faults: [...]                              the fault timeline (plant/faults/fault_file.hpp)
//
// Fault times are seconds from the plant's start on the bus clock. Errors name file, line and
// field; they are thrown as std::runtime_error subclasses (config::ConfigError,
// PlantConfigError, GeometryFileError).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "can_frames/frames/node_map.hpp"
#include "plant/faults/fault_timeline.hpp"
#include "plant/kinematics/geometry_file.hpp"
#include "plant/physics/plant_params.hpp"
#include "plant/rf/rf_params.hpp"

namespace zenith::plant {

struct CanopenSettings {
  std::uint16_t heartbeat_ms = 0;
  std::uint32_t drive_pu_per_rev = 1u << 20;
  std::uint16_t rpdo_timeout_ms = 0;
  std::uint32_t following_error_window_pu = 8192;
  std::uint16_t following_error_timeout_ms = 50;
  std::uint8_t encoder_transmission_type = 254;
  std::uint16_t encoder_cyclic_timer_ms = 10;
};

struct PlantSetup {
  std::string source = "<defaults>";  ///< the file it came from
  PlantParams params = profile("typical");
  GeometryConfig geometry;
  can::NodeMap nodes = can::kDefaultNodeMap;
  CanopenSettings canopen;
  double truth_rate_hz = 100.0;
  std::vector<FaultSpec> faults;
  /// The tracking receiver (node nodes.receiver_node) and its RF model; absent: no receiver.
  std::optional<rf::RfConfig> rf;
};

/// The defaults: typical profile, nominal geometry, default node ids, no faults.
PlantSetup default_plant_setup();
/// Throws (see above).
PlantSetup load_plant_setup(const std::filesystem::path& path);
PlantSetup parse_plant_setup_string(const std::string& yaml_text, const std::string& source_name);

}  // namespace zenith::plant
