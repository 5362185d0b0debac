// The network part of SupervisionInputs, read from the CANopen master after its cycle().
#pragma once

#include "can_frames/frames/scaling.hpp"
#include "controller/canopen/canopen_master.hpp"
#include "controller/supervision/supervisor.hpp"

namespace zenith::ctl {

/// kFaultReactionActive, kFault, kInvalid → kFault; kUnknown → kUnknown; the rest → kHealthy.
DriveHealth drive_health(canopen::DriveState state) noexcept;

/// Sets encoder_frame (a sample during the last cycle), heartbeat_lost, drive, emcy_error_code
/// and following_error_rad (the latest 0x60F4, scaled by drive). Leaves t_ns,
/// beta_alpha_angle_rad, target_held_by_limits and target_rad to the caller.
void fill_from_master(const canopen::CanopenMaster& master, const can::DriveScaling& drive,
                      SupervisionInputs& in) noexcept;

}  // namespace zenith::ctl
