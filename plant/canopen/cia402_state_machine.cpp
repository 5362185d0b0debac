#include "plant/canopen/cia402_state_machine.hpp"

namespace zenith::plant::canopen {
namespace {

bool quick_stop_holds(std::int16_t option) noexcept { return option >= 5 && option <= 8; }

}  // namespace

ControlCommand decode_controlword(std::uint16_t cw) noexcept {
  if ((cw & kCwFaultReset) != 0) return ControlCommand::kNone;
  if ((cw & kCwEnableVoltage) == 0) return ControlCommand::kDisableVoltage;  // has priority
  if ((cw & kCwQuickStop) == 0) return ControlCommand::kQuickStop;
  if ((cw & kCwSwitchOn) == 0) return ControlCommand::kShutdown;
  if ((cw & kCwEnableOperation) == 0) return ControlCommand::kSwitchOn;
  return ControlCommand::kEnableOperation;
}

std::uint16_t state_bits(DriveState state) noexcept {
  switch (state) {
    case DriveState::kNotReadyToSwitchOn:
      return 0x0000;
    case DriveState::kSwitchOnDisabled:
      return kSwSwitchOnDisabled;
    case DriveState::kReadyToSwitchOn:
      return kSwQuickStop | kSwReadyToSwitchOn;
    case DriveState::kSwitchedOn:
      return kSwQuickStop | kSwSwitchedOn | kSwReadyToSwitchOn;
    case DriveState::kOperationEnabled:
      return kSwQuickStop | kSwOperationEnabled | kSwSwitchedOn | kSwReadyToSwitchOn;
    case DriveState::kQuickStopActive:
      return kSwOperationEnabled | kSwSwitchedOn | kSwReadyToSwitchOn;
    case DriveState::kFaultReactionActive:
      return kSwFault | kSwOperationEnabled | kSwSwitchedOn | kSwReadyToSwitchOn;
    case DriveState::kFault:
      return kSwFault;
    case DriveState::kUnknown:  // not states of the model
    case DriveState::kInvalid:
      break;
  }
  return 0;
}

DriveState state_of_statusword(std::uint16_t sw) noexcept {
  // CiA 402 table: x0xx 0000, x1xx 0000, x01x 0001, x01x 0011, x01x 0111, x00x 0111,
  // x0xx 1111, x0xx 1000 (bit 5 is "don't care" where no x01x / x00x is given).
  const unsigned low = sw & 0x0F;
  const bool qs = (sw & kSwQuickStop) != 0;
  const bool sod = (sw & kSwSwitchOnDisabled) != 0;
  if (sod) return low == 0 ? DriveState::kSwitchOnDisabled : DriveState::kNotReadyToSwitchOn;
  switch (low) {
    case 0x0:
      return DriveState::kNotReadyToSwitchOn;
    case 0x1:
      return qs ? DriveState::kReadyToSwitchOn : DriveState::kNotReadyToSwitchOn;
    case 0x3:
      return qs ? DriveState::kSwitchedOn : DriveState::kNotReadyToSwitchOn;
    case 0x7:
      return qs ? DriveState::kOperationEnabled : DriveState::kQuickStopActive;
    case 0xF:
      return DriveState::kFaultReactionActive;
    case 0x8:
      return DriveState::kFault;
    default:
      return DriveState::kNotReadyToSwitchOn;
  }
}

void Cia402StateMachine::power_on() noexcept {
  state_ = DriveState::kNotReadyToSwitchOn;  // transition 0: self-test and initialisation
  state_ = DriveState::kSwitchOnDisabled;    // transition 1: automatic
  fault_reset_bit_ = false;
}

void Cia402StateMachine::power_off() noexcept {
  state_ = DriveState::kNotReadyToSwitchOn;
  fault_reset_bit_ = false;
}

bool Cia402StateMachine::apply_controlword(std::uint16_t cw,
                                           std::int16_t quick_stop_option) noexcept {
  const bool reset_bit = (cw & kCwFaultReset) != 0;
  const bool rising = reset_bit && !fault_reset_bit_;
  fault_reset_bit_ = reset_bit;
  if (state_ == DriveState::kFault) {
    if (!rising) return false;
    state_ = DriveState::kSwitchOnDisabled;  // transition 15
    return true;
  }
  const ControlCommand command = decode_controlword(cw);
  switch (state_) {
    case DriveState::kSwitchOnDisabled:
      if (command == ControlCommand::kShutdown) state_ = DriveState::kReadyToSwitchOn;  // 2
      break;
    case DriveState::kReadyToSwitchOn:
      if (command == ControlCommand::kSwitchOn) state_ = DriveState::kSwitchedOn;  // 3
      if (command == ControlCommand::kEnableOperation) state_ = DriveState::kOperationEnabled;
      if (command == ControlCommand::kDisableVoltage || command == ControlCommand::kQuickStop) {
        state_ = DriveState::kSwitchOnDisabled;  // 7
      }
      break;
    case DriveState::kSwitchedOn:
      if (command == ControlCommand::kShutdown) state_ = DriveState::kReadyToSwitchOn;  // 6
      if (command == ControlCommand::kEnableOperation) state_ = DriveState::kOperationEnabled;
      if (command == ControlCommand::kDisableVoltage || command == ControlCommand::kQuickStop) {
        state_ = DriveState::kSwitchOnDisabled;  // 10
      }
      break;
    case DriveState::kOperationEnabled:
      if (command == ControlCommand::kSwitchOn) state_ = DriveState::kSwitchedOn;              // 5
      if (command == ControlCommand::kShutdown) state_ = DriveState::kReadyToSwitchOn;         // 8
      if (command == ControlCommand::kDisableVoltage) state_ = DriveState::kSwitchOnDisabled;  // 9
      if (command == ControlCommand::kQuickStop) enter_quick_stop(quick_stop_option);          // 11
      break;
    case DriveState::kQuickStopActive:
      if (command == ControlCommand::kDisableVoltage) state_ = DriveState::kSwitchOnDisabled;  // 12
      if (command == ControlCommand::kEnableOperation && quick_stop_holds(quick_stop_option)) {
        state_ = DriveState::kOperationEnabled;  // 16
      }
      break;
    case DriveState::kNotReadyToSwitchOn:
    case DriveState::kFaultReactionActive:
    case DriveState::kFault:
    case DriveState::kUnknown:  // not states of the model
    case DriveState::kInvalid:
      break;
  }
  return false;
}

void Cia402StateMachine::enter_quick_stop(std::int16_t quick_stop_option) noexcept {
  // Option 0 disables the drive function at once: transitions 11 and 12 together.
  state_ = quick_stop_option == 0 ? DriveState::kSwitchOnDisabled : DriveState::kQuickStopActive;
}

void Cia402StateMachine::quick_stop(std::int16_t quick_stop_option) noexcept {
  if (state_ == DriveState::kOperationEnabled) {
    enter_quick_stop(quick_stop_option);
  } else if (state_ == DriveState::kReadyToSwitchOn || state_ == DriveState::kSwitchedOn) {
    state_ = DriveState::kSwitchOnDisabled;
  }
}

void Cia402StateMachine::disable_voltage() noexcept {
  if (state_ == DriveState::kReadyToSwitchOn || state_ == DriveState::kSwitchedOn ||
      state_ == DriveState::kOperationEnabled || state_ == DriveState::kQuickStopActive) {
    state_ = DriveState::kSwitchOnDisabled;
  }
}

void Cia402StateMachine::fault(std::int16_t fault_reaction_option) noexcept {
  if (state_ == DriveState::kFault || state_ == DriveState::kFaultReactionActive) return;
  const bool decelerate = power_stage_on() && fault_reaction_option != 0;
  state_ = decelerate ? DriveState::kFaultReactionActive : DriveState::kFault;  // 13 (and 14)
}

void Cia402StateMachine::standstill(std::int16_t quick_stop_option) noexcept {
  if (state_ == DriveState::kQuickStopActive && !quick_stop_holds(quick_stop_option)) {
    state_ = DriveState::kSwitchOnDisabled;  // 12, automatic after the quick stop
  } else if (state_ == DriveState::kFaultReactionActive) {
    state_ = DriveState::kFault;  // 14
  }
}

bool Cia402StateMachine::power_stage_on() const noexcept {
  return state_ == DriveState::kOperationEnabled || state_ == DriveState::kQuickStopActive ||
         state_ == DriveState::kFaultReactionActive;
}

}  // namespace zenith::plant::canopen
