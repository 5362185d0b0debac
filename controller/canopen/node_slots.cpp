#include "controller/canopen/node_slots.hpp"

namespace zenith::ctl::canopen {
namespace {

constexpr std::array<std::string_view, kDriveCount> kDriveLabels{"DRIVE1", "DRIVE2", "DRIVE3"};
constexpr std::array<std::string_view, kEncoderCount> kEncoderLabels{"ENC1", "ENC2", "ENC3"};

}  // namespace

NodeSlots::NodeSlots(const can::NodeMap& nodes) noexcept : nodes_(nodes) {
  for (int leg = 0; leg < can::kLegCount; ++leg) {
    const auto i = static_cast<unsigned>(leg);
    slots_[static_cast<unsigned>(drive_slot(leg))] =
        NodeSlot{nodes.drive_nodes[i], NodeKind::kDrive, leg, kDriveLabels[i]};
    slots_[static_cast<unsigned>(encoder_slot(leg))] =
        NodeSlot{nodes.encoder_nodes[i], NodeKind::kEncoder, leg, kEncoderLabels[i]};
  }
}

int NodeSlots::slot_of(std::uint8_t node_id) const noexcept {
  for (int s = 0; s < kNodeCount; ++s) {
    if (slots_[static_cast<unsigned>(s)].node_id == node_id) return s;
  }
  return -1;
}

std::string_view NodeSlots::label_of(std::uint8_t node_id) const noexcept {
  if (node_id == 0) return "NETWORK";  // events about the whole network
  const int s = slot_of(node_id);
  return s < 0 ? std::string_view("NODE?") : slots_[static_cast<unsigned>(s)].label;
}

}  // namespace zenith::ctl::canopen
