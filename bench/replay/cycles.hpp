// The controller's output cut into cycles by its SYNC: for each SYNC, the first RPDO1 each drive
// got after it and before the next SYNC. That is what the drives latch at the next SYNC, so it
// is what a replay must reproduce.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "bench/replay/replay_log.hpp"
#include "can_frames/frames/decode_status.hpp"
#include "can_frames/frames/node_map.hpp"

namespace zenith::bench::replay {

struct DriveOutput {
  std::uint16_t controlword = 0;
  std::int32_t target_pu = 0;
  std::int64_t t_ns = 0;
};

struct ControllerCycle {
  std::int64_t sync_ns = 0;
  std::uint8_t sync_counter_or_none = 0;  ///< 1..240; 0: SYNC without counter
  std::array<std::optional<DriveOutput>, can::kLegCount> drives;  ///< legs 1..3
};

/// A SYNC or drive RPDO1 (by identifier) that its codec refused, e.g. a 4-byte RPDO1, a remote
/// request, a SYNC counter of 0. A bad SYNC does not start a cycle: the drives ignore it too.
struct BadFrame {
  std::int64_t t_ns = 0;
  std::uint32_t id = 0;
  can::DecodeResult result;
  std::size_t line_number = 0;  ///< LoggedFrame::line_number
};

struct ControllerOutput {
  std::vector<ControllerCycle> cycles;
  std::vector<BadFrame> bad_frames;
  /// Good RPDO1s before the first SYNC (a log cut mid-run, or a controller that sends its RPDOs
  /// before its SYNC): in no cycle, but counted.
  std::size_t outputs_before_first_sync = 0;
  /// Further RPDO1s to a drive within one cycle: only the first counts, the rest are counted.
  std::size_t repeated_outputs = 0;
};

/// Looks at SYNC (0x080) and the drives' RPDO1 (0x200 + drive) only, by identifier, whatever the
/// frames' `side`; frames are taken in the order given (the bus's). Extended and error frames
/// with those numbers are not theirs and are ignored.
ControllerOutput controller_cycles(const std::vector<LoggedFrame>& frames,
                                   const can::NodeMap& nodes = can::kDefaultNodeMap);

/// The same of a log's frames, read from its file as they come: the cycles are kept (about 90
/// bytes each, 100 a second), not the frames.
ControllerOutput controller_cycles(const LogFrames& frames,
                                   const can::NodeMap& nodes = can::kDefaultNodeMap);

}  // namespace zenith::bench::replay
