#include "controller/supervision/canopen_inputs.hpp"

namespace zenith::ctl {

DriveHealth drive_health(canopen::DriveState state) noexcept {
  using S = canopen::DriveState;
  switch (state) {
    case S::kUnknown:
      return DriveHealth::kUnknown;
    case S::kFaultReactionActive:
    case S::kFault:
    case S::kInvalid:
      return DriveHealth::kFault;
    default:
      return DriveHealth::kHealthy;
  }
}

void fill_from_master(const canopen::CanopenMaster& master, const can::DriveScaling& drive,
                      SupervisionInputs& in) noexcept {
  const auto& pdo = master.inputs();
  for (int leg = 0; leg < kSupervisedLegs; ++leg) {
    const auto i = static_cast<unsigned>(leg);
    in.encoder_frame[i] = pdo.encoder(leg).clock.in_last_cycle > 0;
    in.drive[i] = drive_health(master.drive(leg).state());
    in.following_error_rad[i] =
        can::drive_pu_to_rad(drive, pdo.drive_velocity(leg).following_error_pu);
  }
  for (int slot = 0; slot < kSupervisedNodes; ++slot) {
    const auto i = static_cast<unsigned>(slot);
    in.heartbeat_lost[i] = master.heartbeats().status(slot).lost;
    in.emcy_error_code[i] = master.emcys().status(slot).error_code;
  }
}

}  // namespace zenith::ctl
