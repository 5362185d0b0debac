#include "can_frames/frames/node_map.hpp"

#include <fmt/format.h>

#include "can_frames/frames/canopen_ids.hpp"

namespace zenith::can {

std::string node_name(const NodeMap& nodes, std::uint8_t node) {
  const NodeInfo info = find_node(nodes, node);
  switch (info.role) {
    case NodeRole::kDrive:
      return fmt::format("DRIVE{}", info.leg);
    case NodeRole::kEncoder:
      return fmt::format("ENC{}", info.leg);
    case NodeRole::kReceiver:
      return kReceiverNodeName;
    case NodeRole::kUnknown:
      break;
  }
  return fmt::format("NODE{}", node);
}

std::string validate(const NodeMap& nodes) {
  struct Entry {
    std::string field;
    std::uint8_t id;
  };
  std::array<Entry, 2 * kLegCount + 1> entries;
  for (int i = 0; i < kLegCount; ++i) {
    entries[i] = {fmt::format("drive_nodes[{}]", i), nodes.drive_nodes[i]};
    entries[kLegCount + i] = {fmt::format("encoder_nodes[{}]", i), nodes.encoder_nodes[i]};
  }
  entries[2 * kLegCount] = {"receiver_node", nodes.receiver_node};
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (!is_node_id(entries[i].id)) {
      return fmt::format("{}: node id {} is outside {}..{}", entries[i].field, entries[i].id,
                         kMinNodeId, kMaxNodeId);
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (entries[j].id == entries[i].id) {
        return fmt::format("{}: node id {:#04x} is also {}", entries[i].field, entries[i].id,
                           entries[j].field);
      }
    }
  }
  return {};
}

}  // namespace zenith::can
