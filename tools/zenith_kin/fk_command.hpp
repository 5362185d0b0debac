// `zenith-kin fk`: the plant's general forward solver on the command line.
#pragma once

#include <string>
#include <vector>

namespace zenith::tools {

/// Solves the plant's forward kinematics for α (degrees) with the geometry in `plant_file`
/// (empty: nominal) and returns the text or JSON to print. Throws std::exception with a message
/// for bad input or a failed solve.
std::string run_fk_command(const std::vector<double>& alpha_deg, const std::string& plant_file,
                           bool as_json);

}  // namespace zenith::tools
