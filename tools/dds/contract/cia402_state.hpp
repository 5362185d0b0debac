// The CiA 402 drive state as Zenith's processes name and number it: the plant's drive model holds
// it (PlantTruth.drives[].cia402_state), the controller decodes it from the statusword
// (AcuTelemetry.drive_state), and the bench reads both. One enumeration, one numbering: a value
// means the same state on every topic. How a state is coded in the statusword is left to each
// side (plant/canopen, controller/canopen), so that a mistake in one is caught by the other.
#pragma once

#include <cstdint>
#include <string_view>

namespace zenith::dds::contract {

enum class Cia402State : std::uint8_t {
  kUnknown = 0,  ///< no statusword yet (the controller's view only)
  kNotReadyToSwitchOn = 1,
  kSwitchOnDisabled = 2,
  kReadyToSwitchOn = 3,
  kSwitchedOn = 4,
  kOperationEnabled = 5,
  kQuickStopActive = 6,
  kFaultReactionActive = 7,
  kFault = 8,
  kInvalid = 9,  ///< statusword bits 0..3, 5, 6 form no CiA 402 state (the controller's view only)
};

/// The state's name in events and logs ("operation_enabled"); "unknown" for a value out of range.
constexpr std::string_view to_string(Cia402State state) noexcept {
  switch (state) {
    case Cia402State::kUnknown:
      return "unknown";
    case Cia402State::kNotReadyToSwitchOn:
      return "not_ready_to_switch_on";
    case Cia402State::kSwitchOnDisabled:
      return "switch_on_disabled";
    case Cia402State::kReadyToSwitchOn:
      return "ready_to_switch_on";
    case Cia402State::kSwitchedOn:
      return "switched_on";
    case Cia402State::kOperationEnabled:
      return "operation_enabled";
    case Cia402State::kQuickStopActive:
      return "quick_stop_active";
    case Cia402State::kFaultReactionActive:
      return "fault_reaction_active";
    case Cia402State::kFault:
      return "fault";
    case Cia402State::kInvalid:
      return "invalid";
  }
  return "unknown";
}

}  // namespace zenith::dds::contract
