#include "controller/canopen/drive_commander.hpp"

namespace zenith::ctl::canopen {
namespace {

bool faulty(DriveState s) noexcept {
  return s == DriveState::kFault || s == DriveState::kFaultReactionActive;
}

bool power_stage_off(DriveState s) noexcept {
  return s == DriveState::kSwitchOnDisabled || s == DriveState::kFault ||
         s == DriveState::kNotReadyToSwitchOn;
}

std::int64_t distance(std::int32_t a, std::int32_t b) noexcept {
  const std::int64_t d = static_cast<std::int64_t>(a) - b;
  return d < 0 ? -d : d;
}

}  // namespace

std::string_view to_string(DriveGoal goal) noexcept {
  switch (goal) {
    case DriveGoal::kDisabled:
      return "disabled";
    case DriveGoal::kEnabled:
      return "enabled";
    case DriveGoal::kQuickStop:
      return "quick_stop";
  }
  return "unknown";
}

DriveCommander::DriveCommander(std::uint8_t node, const DriveCommanderConfig& config,
                               EventLog& events) noexcept
    : node_(node), config_(config), events_(events) {}

void DriveCommander::reset() noexcept {
  goal_ = DriveGoal::kDisabled;
  state_ = DriveState::kUnknown;
  statusword_ = 0;
  last_count_ = 0;
  enabled_ = failed_ = frozen_ = false;
  enable_position_pu_ = target_pu_ = 0;
  last_cw_ = kCwDisableVoltage;
  fault_step_ = FaultStep::kPrepare;
  prepare_sent_ = false;
  attempts_ = 0;
  disable_pending_ = disable_forced_ = false;
}

bool DriveCommander::power_off() const noexcept { return power_stage_off(state_); }

void DriveCommander::enable(std::int64_t now_ns) noexcept {
  if (goal_ == DriveGoal::kEnabled && !failed_) return;  // already on its way
  goal_ = DriveGoal::kEnabled;
  failed_ = false;
  progress_since_ns_ = now_ns;
  fault_step_ = FaultStep::kPrepare;
  prepare_sent_ = false;
  attempts_ = 0;
  disable_pending_ = disable_forced_ = false;
}

void DriveCommander::disable(std::int64_t now_ns) noexcept {
  enabled_ = false;
  failed_ = false;
  if (goal_ == DriveGoal::kDisabled && (disable_pending_ || power_off())) return;
  // A disable at once stays so until the next enable.
  const bool forced = goal_ == DriveGoal::kDisabled && disable_forced_;
  goal_ = DriveGoal::kDisabled;
  disable_pending_ = !power_off();
  disable_forced_ = forced;
  disable_requested_ns_ = now_ns;
}

void DriveCommander::disable_at_once(std::int64_t now_ns) noexcept {
  disable(now_ns);
  disable_pending_ = !power_off();
  disable_forced_ = true;
}

void DriveCommander::quick_stop(std::int64_t) noexcept {
  enabled_ = false;
  failed_ = false;
  goal_ = DriveGoal::kQuickStop;
}

void DriveCommander::fail(EventKind kind, std::int64_t now_ns) noexcept {
  failed_ = true;
  events_.push(kind, node_, now_ns, statusword_, static_cast<std::int64_t>(state_));
  // Fall back to a safe goal; the caller decides whether to try again.
  goal_ = DriveGoal::kDisabled;
  disable_pending_ = !power_off();
  disable_forced_ = false;
  disable_requested_ns_ = now_ns;
}

void DriveCommander::observe(const DriveStatusSample& status, std::int64_t now_ns) noexcept {
  const std::uint16_t before = statusword_;
  const bool first = state_ == DriveState::kUnknown;
  statusword_ = status.statusword;
  const DriveState s = decode_drive_state(status.statusword);
  if ((statusword_ & kSwWarning) != 0 && (first || (before & kSwWarning) == 0)) {
    events_.push(EventKind::kDriveWarning, node_, now_ns, statusword_);
  }
  if ((statusword_ & kSwRemote) == 0 && (first || (before & kSwRemote) != 0)) {
    events_.push(EventKind::kDriveNotRemote, node_, now_ns, statusword_);
  }
  if (s == state_) return;
  const DriveState previous = state_;
  state_ = s;
  state_since_ns_ = now_ns;
  progress_since_ns_ = now_ns;
  if (faulty(s) && !faulty(previous)) {
    events_.push(EventKind::kDriveFault, node_, now_ns, statusword_, static_cast<std::int64_t>(s));
    fault_step_ = FaultStep::kPrepare;
    prepare_sent_ = false;
  }
  if (first && goal_ == DriveGoal::kDisabled && !power_off()) {
    // Found running (a previous master left it so): bring it down, with the disable timeout.
    disable_pending_ = true;
    disable_requested_ns_ = now_ns;
  }
  if (enabled_ && s != DriveState::kOperationEnabled) {
    enabled_ = false;
    events_.push(EventKind::kDriveLeftOperation, node_, now_ns, statusword_,
                 static_cast<std::int64_t>(s));
    if (goal_ == DriveGoal::kEnabled) {
      goal_ = DriveGoal::kDisabled;  // no automatic re-enable
      disable_pending_ = !power_off();
      disable_forced_ = false;
      disable_requested_ns_ = now_ns;
    }
  }
}

DriveOutput DriveCommander::update(const DriveStatusSample& status, std::int64_t now_ns) noexcept {
  if (status.clock.count == 0) {
    // No status ever: nothing is sent, but an enable request still times out.
    if (goal_ == DriveGoal::kEnabled && now_ns - progress_since_ns_ > config_.state_timeout_ns) {
      fail(EventKind::kDriveSequenceTimeout, now_ns);
    }
    return DriveOutput{};
  }
  if (status.clock.count != last_count_) {
    last_count_ = status.clock.count;
    observe(status, now_ns);
  }
  std::uint16_t cw = kCwDisableVoltage;
  switch (goal_) {
    case DriveGoal::kEnabled:
      cw = enable_cw(status, now_ns);
      break;
    case DriveGoal::kQuickStop:
      cw = quick_stop_cw();
      break;
    case DriveGoal::kDisabled:
      cw = disable_cw(now_ns);
      break;
  }
  last_cw_ = cw;
  DriveOutput out;
  out.send = true;
  out.controlword = cw;
  out.target_pu = enabled_ ? target_pu_ : status.position_actual_pu;
  return out;
}

std::uint16_t DriveCommander::enable_cw(const DriveStatusSample& status,
                                        std::int64_t now_ns) noexcept {
  if (state_ == DriveState::kOperationEnabled) {
    if (!enabled_) {
      enabled_ = true;
      enable_position_pu_ = status.position_actual_pu;
      target_pu_ = enable_position_pu_;
      events_.push(EventKind::kDriveEnabled, node_, now_ns, statusword_, enable_position_pu_);
    }
    return kCwEnableOperation;
  }
  if (state_ == DriveState::kFault) return fault_reset_cw(now_ns);
  std::int64_t limit = config_.state_timeout_ns;
  if (state_ == DriveState::kQuickStopActive) limit += config_.quick_stop_wait_ns;
  if (now_ns - progress_since_ns_ > limit) {
    fail(EventKind::kDriveSequenceTimeout, now_ns);
    return disable_cw(now_ns);
  }
  switch (state_) {
    case DriveState::kSwitchOnDisabled:
      return kCwShutdown;
    case DriveState::kReadyToSwitchOn:
      return kCwSwitchOn;
    case DriveState::kSwitchedOn:
      return kCwEnableOperation;
    case DriveState::kQuickStopActive:
      return quick_stop_wait_cw(now_ns);
    case DriveState::kInvalid:
    case DriveState::kUnknown:
      return last_cw_;  // say nothing new until the drive makes sense again
    default:
      return kCwDisableVoltage;  // not ready to switch on, fault reaction active: wait
  }
}

std::uint16_t DriveCommander::fault_reset_cw(std::int64_t now_ns) noexcept {
  if (fault_step_ == FaultStep::kPrepare) {
    if (!prepare_sent_) {
      prepare_sent_ = true;  // bit 7 low for one RPDO, so that the next one is a rising edge
      return kCwDisableVoltage;
    }
    fault_step_ = FaultStep::kAssert;
    assert_since_ns_ = now_ns;
    return kCwFaultReset;
  }
  if (now_ns - assert_since_ns_ <= config_.state_timeout_ns) return kCwFaultReset;
  if (++attempts_ >= config_.fault_reset_attempts) {
    fail(EventKind::kDriveFaultResetFailed, now_ns);
    return kCwDisableVoltage;
  }
  fault_step_ = FaultStep::kPrepare;
  prepare_sent_ = true;  // this 0x00 is the low phase of the next attempt
  return kCwDisableVoltage;
}

std::uint16_t DriveCommander::quick_stop_wait_cw(std::int64_t now_ns) const noexcept {
  // Let the drive finish its own quick stop ramp; one that holds in quick stop active
  // (0x605A 5..8) is then disabled.
  return now_ns - state_since_ns_ < config_.quick_stop_wait_ns ? kCwQuickStop : kCwDisableVoltage;
}

std::uint16_t DriveCommander::disable_cw(std::int64_t now_ns) noexcept {
  if (disable_pending_ && power_off()) {
    disable_pending_ = false;
    events_.push(EventKind::kDriveDisabled, node_, now_ns, statusword_,
                 static_cast<std::int64_t>(state_));
  }
  if (disable_pending_ && !disable_forced_ &&
      now_ns - disable_requested_ns_ > config_.disable_timeout_ns) {
    disable_forced_ = true;
    events_.push(EventKind::kDriveSequenceTimeout, node_, now_ns, statusword_,
                 static_cast<std::int64_t>(state_));
  }
  if (disable_forced_) return kCwDisableVoltage;
  switch (state_) {
    case DriveState::kOperationEnabled:
      return kCwSwitchOn;  // disable operation
    case DriveState::kSwitchedOn:
      return kCwShutdown;
    case DriveState::kQuickStopActive:
      return quick_stop_wait_cw(now_ns);
    default:
      return kCwDisableVoltage;
  }
}

std::uint16_t DriveCommander::quick_stop_cw() const noexcept {
  switch (state_) {
    case DriveState::kOperationEnabled:
    case DriveState::kQuickStopActive:
    case DriveState::kSwitchedOn:
    case DriveState::kReadyToSwitchOn:
      return kCwQuickStop;
    default:
      return kCwDisableVoltage;
  }
}

bool DriveCommander::set_target_pu(std::int32_t target_pu, std::int64_t now_ns) noexcept {
  if (!enabled_ || frozen_) return false;
  if (config_.max_target_step_pu != 0 &&
      distance(target_pu, target_pu_) > static_cast<std::int64_t>(config_.max_target_step_pu)) {
    events_.push(EventKind::kTargetRejected, node_, now_ns, static_cast<std::uint32_t>(target_pu),
                 target_pu_);
    return false;
  }
  target_pu_ = target_pu;
  return true;
}

}  // namespace zenith::ctl::canopen
