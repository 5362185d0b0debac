// NMT node control (0x000) and heartbeat / boot-up (0x700 + node), CiA 301.
#pragma once

#include <cstdint>

#include "can_frames/bus/can_frame.hpp"
#include "can_frames/frames/canopen_values.hpp"
#include "can_frames/frames/decode_status.hpp"

namespace zenith::can {

struct NmtFrame {
  NmtCommand command = NmtCommand::kStart;
  std::uint8_t node = 0;  ///< 1..127, or 0 for all nodes
  bool operator==(const NmtFrame&) const = default;
};

/// Heartbeat; the boot-up message is a heartbeat with state kBootUp.
struct Heartbeat {
  std::uint8_t node = 1;  ///< producer, 1..127
  NmtState state = NmtState::kBootUp;
  bool operator==(const Heartbeat&) const = default;
};

// Encoders take in-range fields (as the decoder would accept them); out-of-range fields are
// written as given, masked to their bits. Decoders check id, length and values (see
// DecodeStatus) and write `out` only on kOk.

/// id 0x000, len 2: command, node.
CanFrame encode(const NmtFrame& nmt) noexcept;
DecodeResult decode(const CanFrame& frame, NmtFrame& out) noexcept;

/// id 0x700 + node, len 1: state (0, 4, 5 or 127).
CanFrame encode(const Heartbeat& heartbeat) noexcept;
DecodeResult decode(const CanFrame& frame, Heartbeat& out) noexcept;

}  // namespace zenith::can
