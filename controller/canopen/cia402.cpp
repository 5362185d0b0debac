#include "controller/canopen/cia402.hpp"

namespace zenith::ctl::canopen {

std::string_view to_string(DriveState state) noexcept {
  switch (state) {
    case DriveState::kUnknown:
      return "unknown";
    case DriveState::kNotReadyToSwitchOn:
      return "not_ready_to_switch_on";
    case DriveState::kSwitchOnDisabled:
      return "switch_on_disabled";
    case DriveState::kReadyToSwitchOn:
      return "ready_to_switch_on";
    case DriveState::kSwitchedOn:
      return "switched_on";
    case DriveState::kOperationEnabled:
      return "operation_enabled";
    case DriveState::kQuickStopActive:
      return "quick_stop_active";
    case DriveState::kFaultReactionActive:
      return "fault_reaction_active";
    case DriveState::kFault:
      return "fault";
    case DriveState::kInvalid:
      return "invalid";
  }
  return "unknown";
}

}  // namespace zenith::ctl::canopen
