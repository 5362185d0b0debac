// One line per frame for people: the message name and its signals with units, and the joint
// angle where the frame carries one. Used by `zenith-candump --decode`; allocates (not for the
// real-time path).
//   "ENC1_POSITION position=12345 counts (67.81°)"
//   "DRIVE2_HEARTBEAT state=operational"
//   "RCV_LEVEL level=-85.23 dBm cn0=45.67 dB-Hz locked=1 level_valid=1 interference=0 counter=17"
//   "DRIVE1_SDO_SERVER abort index=0x6060 subindex=0x00 abort_code=0x06020000
//   (object_does_not_exist)" "DRIVE1_STATUS wrong_length: 4 bytes 37 02 00 00" "unknown id=0x123
//   len=2 data=01 02"
#pragma once

#include <cstdint>
#include <string>

#include "can_frames/bus/can_frame.hpp"
#include "can_frames/frames/can_config.hpp"
#include "can_frames/frames/frame_spec.hpp"
#include "can_frames/frames/node_map.hpp"

namespace zenith::can {

/// The name of a frame on the bus: "SYNC", "ENC1_POSITION", "NODE42_HEARTBEAT".
std::string message_name(FrameType type, std::uint8_t node, const NodeMap& nodes);

/// Angles use the config's scaling.
std::string describe(const CanFrame& frame, const CanConfig& config);
/// Angles use the default scaling.
std::string describe(const CanFrame& frame, const NodeMap& nodes);

}  // namespace zenith::can
