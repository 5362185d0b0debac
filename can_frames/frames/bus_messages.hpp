// The frame table expanded over a node map: one message per concrete identifier, as the DBC
// file and the frame reference list them. Frame types sharing an identifier (the SDO
// channels) become one message, multiplexed by their command specifier.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "can_frames/frames/frame_spec.hpp"
#include "can_frames/frames/node_map.hpp"

namespace zenith::can {

/// The ACU's name on the bus (DBC BU_).
inline constexpr const char* kAcuNodeName = "ACU";

struct BusMessage {
  std::string name;  ///< "SYNC", "ENC1_POSITION", "RCV_LEVEL"
  std::uint32_t id = 0;
  std::uint8_t node = 0;                 ///< 0 for fixed identifiers
  std::uint8_t dlc = 0;                  ///< the largest length of its frame types
  std::vector<const FrameSpec*> frames;  ///< in table order; several when multiplexed
  std::string transmitter;
  std::vector<std::string> receivers;
};

/// Every message, sorted by identifier.
std::vector<BusMessage> bus_messages(const NodeMap& nodes);

/// Node names in BU_ order: ACU, then drives and encoders of legs 1..3, then the receiver.
std::vector<std::string> bus_node_names(const NodeMap& nodes);

}  // namespace zenith::can
