// A recorded log becomes a test case: the pointing the log's upper encoders show
// (the patent's estimate) as an ephemeris the controller is commanded to follow, so that the
// plant reproduces the recorded sensor trajectories, and the faults the log shows as the
// case's fault timeline: silent encoders, EMCY from a drive, missing heartbeats, SYNC gaps. The
// criteria are a starting point for the user to edit.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "bench/cases/test_case.hpp"
#include "bench/replay/replay_log.hpp"

namespace zenith::bench::replay {

struct ImportedFault {
  double at_s = 0;
  std::optional<double> duration_s;  ///< absent: to the end
  std::string target;                ///< encoder_2, drive_1, bus
  std::string kind;                  ///< dropout, drive_fault, heartbeat_stop, frame_loss
  std::uint32_t code = 0;            ///< drive_fault: the EMCY code
  std::string evidence;              ///< what in the log shows it, for the case's comments
};

struct ImportedCase {
  std::string name;
  double duration_s = 0;
  std::vector<TablePoint> ephemeris;  ///< t_s from the log's start, site az/el
  std::vector<ImportedFault> faults;
  std::vector<std::string> notes;  ///< what could not be reproduced, and why
};

/// Reads the log's story. `name` is the case's name ([a-z0-9-]+).
ImportedCase import_log(const RecordedLog& log, const std::string& name);

/// The case file's text; `csv_name` is the ephemeris file beside it.
std::string case_yaml(const ImportedCase& imported, const std::string& log_name,
                      const std::string& csv_name);

/// The ephemeris CSV (t_s,az_deg,el_deg).
std::string ephemeris_csv(const ImportedCase& imported);

}  // namespace zenith::bench::replay
