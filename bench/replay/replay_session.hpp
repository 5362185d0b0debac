// Replaying a recorded log into a controller: a private built-in bus in virtual
// time, the controller under test as a child, and the bench as the plant's stand-in. It sends
// the log's plant-side frames (encoder and drive PDOs, heartbeats, EMCY) at their recorded
// times, timed so that each ends its transmission when the recorded one did, gives the
// controller's SDO requests the recorded nodes' responses (at their times, or as answers),
// sends the controller the commands
// of the case that made the log (if known), and records what the controller puts on the bus.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "bench/replay/cycles.hpp"
#include "bench/replay/replay_log.hpp"
#include "bench/run/case_commands.hpp"

namespace zenith::bench::replay {

struct ReplayOptions {
  std::string controller_path;
  std::string canbus_path;
  std::filesystem::path out_dir;
  std::optional<std::filesystem::path> controller_config;  ///< zenith-acu --config
  std::string mode = "workspace";
  std::vector<Command> commands;  ///< case time = the log's time (see log_time_offset_ns)
  /// SDO responses: at their recorded times (a log of the same controller, e.g. the bench's), or
  /// as answers to the controller's requests, the recorded ones in order (timing differs).
  bool answer_sdo = false;
};

struct ReplayRun {
  std::vector<LoggedFrame> controller_frames;  ///< what the controller sent, bus time
  std::size_t plant_frames_sent = 0;
  std::size_t sdo_answered = 0;
  std::size_t sdo_unanswered = 0;  ///< requests the log has no answer for
  std::int64_t offset_ns = 0;      ///< bus time of the log's time 0
};

/// Bus time of the log's first frame: the log's own time when it looks like a bench log (bus
/// time from 0, under a minute), else 10 ms (a field log with wall-clock stamps).
std::int64_t log_time_offset_ns(const RecordedLog& log);

/// Runs the replay. Throws std::runtime_error with the reason when the controller does not come
/// up or rejects a command.
ReplayRun run_replay(const RecordedLog& log, const ReplayOptions& options);

}  // namespace zenith::bench::replay
