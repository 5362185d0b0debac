// Writes can_frames/zenith.dbc: the frame table as a Vector DBC file, one BO_ per concrete
// identifier (per node for node-addressed frames), little-endian signals (@1), CM_ comments
// from the table's descriptions, VAL_ tables for enumerated signals, and the cycle times as
// GenMsgCycleTime. The SDO channels are multiplexed by their command specifier (M / mN).
#pragma once

#include <string>

#include "can_frames/frames/node_map.hpp"

namespace zenith::can {

/// The whole file. Throws std::logic_error if the table cannot be written as DBC (a signal
/// shared by some but not all frame types of a multiplexed message).
std::string dbc_text(const NodeMap& nodes);

}  // namespace zenith::can
