// The parameters of the control law's configuration (ControlConfig), one table per part of the
// `control:` section of zenith-acu's file (docs/acu-config.md). validate(ControlConfig) checks
// their ranges; controller/config reads them and writes their docs table and example from here.
#pragma once

#include <span>

#include "controller/control/control_config.hpp"
#include "tools/config/param_table.hpp"

namespace zenith::ctl::params {

using namespace config::params;  // the table mechanism

std::span<const Param<MountGeometry>> geometry_params();
std::span<const Param<MountAlignment>> alignment_params();
std::span<const Param<JointLimits>> joint_params();
/// slew: and track: (TrajectoryLimits).
std::span<const Param<TrajectoryLimits>> trajectory_params();
std::span<const Param<LoopGains>> gain_params();
std::span<const Param<Pointing>> stow_params();
std::span<const Param<WorkspaceLimits>> workspace_params();
/// The scalars directly under control:.
std::span<const Param<ControlConfig>> control_params();

/// The problem of the first out-of-range parameter, as "gains.kp: expected ...", or empty.
std::string check_control_ranges(const ControlConfig& c);
/// The rows of every table above, with `c`'s values as defaults, in the file's order.
std::vector<DocRow> control_rows(const ControlConfig& c);

}  // namespace zenith::ctl::params
