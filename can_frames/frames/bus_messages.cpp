#include "can_frames/frames/bus_messages.hpp"

#include <algorithm>

#include "can_frames/frames/describe.hpp"
#include "can_frames/frames/frame_table.hpp"

namespace zenith::can {
namespace {

struct RoleNode {
  std::uint8_t role_bit;
  std::uint8_t node;
};

std::vector<RoleNode> nodes_in_bus_order(const NodeMap& nodes) {
  std::vector<RoleNode> out;
  for (std::uint8_t n : nodes.drive_nodes) out.push_back({kRoleDrives, n});
  for (std::uint8_t n : nodes.encoder_nodes) out.push_back({kRoleEncoders, n});
  out.push_back({kRoleReceiver, nodes.receiver_node});
  return out;
}

}  // namespace

std::vector<std::string> bus_node_names(const NodeMap& nodes) {
  std::vector<std::string> names{kAcuNodeName};
  for (const RoleNode& rn : nodes_in_bus_order(nodes)) names.push_back(node_name(nodes, rn.node));
  return names;
}

std::vector<BusMessage> bus_messages(const NodeMap& nodes) {
  std::vector<BusMessage> out;
  for (const FrameSpec& spec : kFrameTable) {
    // One entry per message name: its first frame type collects the others.
    const auto first = std::find_if(kFrameTable.begin(), kFrameTable.end(), [&](const auto& f) {
      return f.message_name == spec.message_name;
    });
    if (&*first != &spec) continue;
    std::vector<const FrameSpec*> group;
    for (const FrameSpec& f : kFrameTable) {
      if (f.message_name == spec.message_name) group.push_back(&f);
    }
    std::uint8_t dlc = 0;
    for (const FrameSpec* f : group) dlc = std::max(dlc, f->max_len);

    if (!spec.plus_node) {
      BusMessage m{std::string(spec.message_name), spec.id_base, 0, dlc, group, kAcuNodeName, {}};
      for (const RoleNode& rn : nodes_in_bus_order(nodes)) {
        if ((spec.roles & rn.role_bit) != 0) m.receivers.push_back(node_name(nodes, rn.node));
      }
      out.push_back(std::move(m));
      continue;
    }
    for (const RoleNode& rn : nodes_in_bus_order(nodes)) {
      if ((spec.roles & rn.role_bit) == 0) continue;
      const std::string node = node_name(nodes, rn.node);
      const bool to_node = spec.direction == Direction::kAcuToNode;
      out.push_back({message_name(spec.type, rn.node, nodes),
                     static_cast<std::uint32_t>(spec.id_base + rn.node),
                     rn.node,
                     dlc,
                     group,
                     to_node ? kAcuNodeName : node,
                     {to_node ? node : std::string(kAcuNodeName)}});
    }
  }
  std::sort(out.begin(), out.end(),
            [](const BusMessage& a, const BusMessage& b) { return a.id < b.id; });
  return out;
}

}  // namespace zenith::can
