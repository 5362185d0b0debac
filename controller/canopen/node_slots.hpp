// The six nodes the master owns, as fixed slots: drives of legs 1..3 in slots 0..2, encoders of
// legs 1..3 in slots 3..5. Every per-node table in the master is indexed by slot, so a frame's
// node id is looked up once and nothing is keyed by id afterwards.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "can_frames/frames/node_map.hpp"

namespace zenith::ctl::canopen {

inline constexpr int kDriveCount = can::kLegCount;
inline constexpr int kEncoderCount = can::kLegCount;
inline constexpr int kNodeCount = kDriveCount + kEncoderCount;

enum class NodeKind : std::uint8_t { kDrive, kEncoder };

struct NodeSlot {
  std::uint8_t node_id = 0;
  NodeKind kind = NodeKind::kDrive;
  int leg_index = 0;       ///< 0..2 (leg 1..3)
  std::string_view label;  ///< "DRIVE1".."DRIVE3", "ENC1".."ENC3", as in docs/can-frames.md
};

constexpr int drive_slot(int leg_index) noexcept { return leg_index; }
constexpr int encoder_slot(int leg_index) noexcept { return kDriveCount + leg_index; }

class NodeSlots {
 public:
  explicit NodeSlots(const can::NodeMap& nodes) noexcept;

  const NodeSlot& operator[](int slot) const noexcept {
    return slots_[static_cast<unsigned>(slot)];
  }
  /// The slot of a node id, or -1 for a node the master does not own.
  int slot_of(std::uint8_t node_id) const noexcept;
  /// The label of a node id; "NETWORK" for 0, "NODE?" for nodes not in the map.
  std::string_view label_of(std::uint8_t node_id) const noexcept;
  const can::NodeMap& node_map() const noexcept { return nodes_; }

 private:
  can::NodeMap nodes_;
  std::array<NodeSlot, kNodeCount> slots_{};
};

}  // namespace zenith::ctl::canopen
