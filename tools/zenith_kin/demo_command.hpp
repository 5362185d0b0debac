// `zenith-kin demo`: an overhead pass through the controller IK, the plant's real mechanism and
// the patent's estimator, showing what each loop would see.
#pragma once

#include <string>

namespace zenith::tools {

/// Runs the demo and returns its report. Throws std::exception for a bad plant file.
std::string run_demo_command(const std::string& plant_file, double drive_offset_deg, bool as_json);

}  // namespace zenith::tools
