// `zenith-bench replay LOG`: a recorded log into a controller, and where its output departs
// from the recorded controller's.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace zenith::bench {

struct ReplayCommandOptions {
  std::string log;
  std::string controller_path, canbus_path;
  std::string out_dir;                   ///< default: a new folder under out/
  std::optional<std::string> case_file;  ///< whose commands to send; default: the log's case
  std::optional<std::string> controller_config;
  std::optional<std::string> mode;
  std::vector<std::string> tolerances;  ///< "target_pu=5", ...
  bool answer_sdo = false;              ///< --sdo answer
  std::string interface;  ///< only this interface's frames (after the maps); empty: all
  std::vector<std::string> interface_maps;  ///< "OLD=NEW", "*=NEW"
  bool no_report = false;
};

/// Exit status: 0 the outputs agree within the tolerances, 1 they diverge, 2 unreadable input
/// or a set-up error (message on stderr).
int replay_command(const ReplayCommandOptions& options);

}  // namespace zenith::bench
