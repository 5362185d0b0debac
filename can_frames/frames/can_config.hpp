// Everything the frame layer needs to know about one installation: the node map and the
// scaling of each device. The defaults describe Zenith's plant and the committed DBC and docs.
#pragma once

#include <array>
#include <string>

#include "can_frames/frames/node_map.hpp"
#include "can_frames/frames/scaling.hpp"

namespace zenith::can {

struct CanConfig {
  NodeMap nodes;
  std::array<EncoderScaling, kLegCount> encoders{};  ///< legs 1..3 (each its own zero offset)
  DriveScaling drive;                                ///< the three drives and gears are alike
};

inline constexpr CanConfig kDefaultCanConfig{};

/// Empty when usable, otherwise a message naming the field, e.g.
/// "encoders[2].zero_offset_counts: 70000 must be below counts_per_rev (65536)".
std::string validate(const CanConfig& config);

}  // namespace zenith::can
