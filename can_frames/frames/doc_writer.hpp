// Writes docs/can-frames.md, the frame reference: the node map, the scaling, the decoding
// rules, every message on the bus, and per frame type its identifier, length, direction and
// signal table (bits, type, unit, range, CANopen object), then the value tables.
#pragma once

#include <string>

#include "can_frames/frames/can_config.hpp"

namespace zenith::can {

/// The whole Markdown page.
std::string frame_reference_markdown(const CanConfig& config);

}  // namespace zenith::can
