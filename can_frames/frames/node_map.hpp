// Which CANopen node is which device. Legs are numbered 1..3 as in DESIGN.md §2: the drive of
// leg i turns the lower joint α_i, the encoder of leg i reads the upper joint β_i. The tracking
// receiver (the beacon's level for step track and scans) belongs to no leg.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace zenith::can {

inline constexpr int kLegCount = 3;

struct NodeMap {
  std::array<std::uint8_t, kLegCount> drive_nodes{1, 2, 3};             ///< legs 1..3
  std::array<std::uint8_t, kLegCount> encoder_nodes{0x11, 0x12, 0x13};  ///< legs 1..3
  std::uint8_t receiver_node = 0x21;                                    ///< tracking receiver
};

inline constexpr NodeMap kDefaultNodeMap{};

enum class NodeRole : std::uint8_t { kUnknown, kDrive, kEncoder, kReceiver };

struct NodeInfo {
  NodeRole role = NodeRole::kUnknown;
  int leg = 0;  ///< 1..3; 0 when the role is kUnknown or kReceiver
};

/// The role and leg of a node id; kUnknown for ids not in the map. Drives and encoders are
/// looked up first, so a map that validate() refuses still finds them as before.
constexpr NodeInfo find_node(const NodeMap& nodes, std::uint8_t node) noexcept {
  for (int i = 0; i < kLegCount; ++i) {
    if (nodes.drive_nodes[i] == node) return {NodeRole::kDrive, i + 1};
    if (nodes.encoder_nodes[i] == node) return {NodeRole::kEncoder, i + 1};
  }
  if (nodes.receiver_node == node) return {NodeRole::kReceiver, 0};
  return {};
}

/// The receiver's DBC node name.
inline constexpr const char* kReceiverNodeName = "RCV";

/// "DRIVE1".."DRIVE3", "ENC1".."ENC3", "RCV", or "NODE<decimal id>" for nodes not in the map.
/// These are the DBC node names (BU_) and the prefixes of per-node message names.
std::string node_name(const NodeMap& nodes, std::uint8_t node);

/// Empty when every id is in 1..127 and all seven differ; otherwise a message naming the field,
/// e.g. "encoder_nodes[1]: 0x01 is also drive_nodes[0]".
std::string validate(const NodeMap& nodes);

}  // namespace zenith::can
