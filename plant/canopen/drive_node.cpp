#include "plant/canopen/drive_node.hpp"

#include <stdexcept>

#include "can_frames/frames/pdo.hpp"

namespace zenith::plant::canopen {
namespace {

std::uint32_t raw(std::int32_t v) noexcept { return static_cast<std::uint32_t>(v); }

std::int64_t magnitude(std::int32_t v) noexcept {
  const auto w = static_cast<std::int64_t>(v);
  return w < 0 ? -w : w;
}

}  // namespace

DriveNode::DriveNode(const DriveConfig& config)
    : SlaveNode(slave_config_of(config, kDriveDeviceType)) {
  if (config.quick_stop_option_code < 0 || config.quick_stop_option_code > 8 ||
      config.fault_reaction_option_code < 0 || config.fault_reaction_option_code > 2 ||
      config.abort_connection_option_code < 0 || config.abort_connection_option_code > 3) {
    throw std::invalid_argument("drive: option code out of range");
  }
  rpdo1_ = add_rpdo(1, 1, config.rpdo_timeout_ms, {0x60400010, 0x607A0020});
  tpdo1_ = add_tpdo(1, 1, 0, {0x60410010, 0x60640020});
  tpdo2_ = add_tpdo(2, 1, 0, {0x606C0020, 0x60F40020});
  ObjectDictionary& d = od();
  const auto i16 = [](std::int16_t v) { return static_cast<std::uint32_t>(v); };
  abort_connection_option_ =
      d.add(0x6007, 0, DataType::kInteger16, Access::kReadWrite,
            i16(config.abort_connection_option_code), {0, 3}, "abort connection option code");
  controlword_ = d.add(0x6040, 0, DataType::kUnsigned16, Access::kReadWrite, 0, "controlword");
  d.add(0x6041, 0, DataType::kUnsigned16, Access::kReadOnly, 0, "statusword");
  quick_stop_option_ = d.add(0x605A, 0, DataType::kInteger16, Access::kReadWrite,
                             i16(config.quick_stop_option_code), {0, 8}, "quick stop option code");
  fault_reaction_option_ =
      d.add(0x605E, 0, DataType::kInteger16, Access::kReadWrite,
            i16(config.fault_reaction_option_code), {0, 2}, "fault reaction option code");
  mode_ = d.add(0x6060, 0, DataType::kInteger8, Access::kReadWrite, kModeCyclicSynchronousPosition,
                "modes of operation");
  d.add(0x6061, 0, DataType::kInteger8, Access::kReadOnly, kModeCyclicSynchronousPosition,
        "modes of operation display");
  d.add(0x6064, 0, DataType::kInteger32, Access::kReadOnly, 0, "position actual value (pu)");
  fe_window_ = d.add(0x6065, 0, DataType::kUnsigned32, Access::kReadWrite,
                     config.following_error_window_pu, "following error window (pu)");
  fe_timeout_ms_ = d.add(0x6066, 0, DataType::kUnsigned16, Access::kReadWrite,
                         config.following_error_timeout_ms, "following error time out (ms)");
  d.add(0x606C, 0, DataType::kInteger32, Access::kReadOnly, 0, "velocity actual value (pu/s)");
  target_ = d.add(0x607A, 0, DataType::kInteger32, Access::kReadWrite, 0, "target position (pu)");
  d.add(0x60C2, 0, DataType::kUnsigned8, Access::kConst, 2,
        "interpolation time period: highest sub-index");
  d.add(0x60C2, 1, DataType::kUnsigned8, Access::kReadWrite, 10,
        "interpolation time period value (stored, not applied)");
  d.add(0x60C2, 2, DataType::kInteger8, Access::kReadWrite, static_cast<std::uint8_t>(-3),
        "interpolation time index (stored, not applied)");
  d.add(0x60F4, 0, DataType::kInteger32, Access::kReadOnly, 0, "following error actual (pu)");
  d.add(0x6502, 0, DataType::kUnsigned32, Access::kConst, 1u << 7, "supported drive modes (CSP)");
}

std::int16_t DriveNode::quick_stop_option() const noexcept {
  return static_cast<std::int16_t>(object_dictionary().get_numeric(quick_stop_option_));
}

std::int16_t DriveNode::fault_reaction_option() const noexcept {
  return static_cast<std::int16_t>(object_dictionary().get_numeric(fault_reaction_option_));
}

std::uint16_t DriveNode::statusword() const noexcept {
  const DriveState s = state_machine_.state();
  auto sw = static_cast<std::uint16_t>(state_bits(s) | kSwRemote);
  if (s == DriveState::kReadyToSwitchOn || s == DriveState::kSwitchedOn ||
      state_machine_.power_stage_on()) {
    sw |= kSwVoltageEnabled;
  }
  if (warning_) sw |= kSwWarning;
  if (feedback_.internal_limit) sw |= kSwInternalLimitActive;
  if (s == DriveState::kOperationEnabled) {
    const bool halted = (object_dictionary().get(controlword_) & kCwHalt) != 0;
    if (!halted) sw |= kSwCspFollowsCommand;
    const std::uint32_t window = object_dictionary().get(fe_window_);
    const bool within =
        window == kFollowingErrorWindowOff || magnitude(feedback_.following_error_pu) <= window;
    if (feedback_.standstill && (halted || within)) sw |= kSwTargetReached;
  }
  if (following_error_) sw |= kSwCspFollowingError;
  return sw;
}

void DriveNode::set_feedback(const DriveFeedback& feedback) noexcept {
  feedback_ = feedback;
  if (!feedback.standstill) return;
  const DriveState before = state_machine_.state();
  state_machine_.standstill(quick_stop_option());
  state_changed(before, demand_.target_latched_ns);
}

void DriveNode::inject_fault(std::uint16_t error_code, std::int64_t now_ns, FrameSink& out,
                             const std::array<std::uint8_t, 5>& manufacturer_data) noexcept {
  if (!powered()) return;
  enter_fault(error_code, now_ns, out, manufacturer_data);
}

void DriveNode::enter_fault(std::uint16_t error_code, std::int64_t now_ns, FrameSink& out,
                            const std::array<std::uint8_t, 5>& manufacturer_data) noexcept {
  const DriveState before = state_machine_.state();
  state_machine_.fault(fault_reaction_option());
  state_changed(before, now_ns);
  raise_error(error_code, now_ns, out, manufacturer_data);
}

void DriveNode::apply_controlword(std::uint16_t controlword, std::int64_t now_ns,
                                  FrameSink& out) noexcept {
  od().set(controlword_, controlword);
  const DriveState before = state_machine_.state();
  if (state_machine_.apply_controlword(controlword, quick_stop_option())) {
    following_error_ = false;
    fe_exceeding_ = false;
    clear_all_errors(now_ns, out);  // the error reset EMCY
  }
  state_changed(before, now_ns);
}

void DriveNode::state_changed(DriveState before, std::int64_t now_ns) noexcept {
  const DriveState now = state_machine_.state();
  if (now == DriveState::kOperationEnabled && before != DriveState::kOperationEnabled) {
    // Enabling: hold where the joint stands until the first latched target; the RPDO timeout
    // and following error monitors start afresh.
    demand_.csp_target_pu = feedback_.position_actual_pu;
    demand_.target_latched_ns = now_ns;
    target_pending_ = false;
    rpdo_watch_start_ns_ = now_ns;
    fe_exceeding_ = false;
  }
  demand_.power_stage_enabled = state_machine_.power_stage_on();
  demand_.quick_stop_active =
      now == DriveState::kQuickStopActive || now == DriveState::kFaultReactionActive;
  demand_.fault_reaction_active = now == DriveState::kFaultReactionActive;
  demand_.halt = now == DriveState::kOperationEnabled &&
                 (object_dictionary().get(controlword_) & kCwHalt) != 0;
  demand_.quick_stop_option_code = quick_stop_option();
}

void DriveNode::on_other_frame(const can::TimedFrame& frame, FrameSink& out) noexcept {
  if (frame.frame.id == (object_dictionary().get(rpdo1_.cob_id) & can::kStandardIdMask)) {
    receive_rpdo(frame, out);
  }
}

void DriveNode::receive_rpdo(const can::TimedFrame& frame, FrameSink& out) noexcept {
  if (!operational() || !pdo_enabled(rpdo1_)) return;
  const std::int64_t t = frame.t_ns;
  can::DriveCommand command;
  if (frame.frame.len != 6 || !can::decode(frame.frame, command).ok()) {
    // CiA 301: a PDO whose length does not match its mapping is not processed.
    raise_error(frame.frame.len < 6 ? kEmcyPdoLengthError : kEmcyPdoLengthExceeded, t, out);
    return;
  }
  clear_error(kEmcyPdoLengthError, t, out);
  clear_error(kEmcyPdoLengthExceeded, t, out);
  clear_error(kEmcyRpdoTimeout, t, out);
  rpdo_watch_start_ns_ = t;
  // The controlword acts at once, the target at the next SYNC (CSP). Controlword first, so that
  // enabling (which holds the position actual) does not swallow the target sent with it.
  apply_controlword(command.controlword, t, out);
  od().set(target_, raw(command.target_position_pu));
  target_pending_ = true;
}

void DriveNode::on_sync(const can::TimedFrame& sync, FrameSink& out) noexcept {
  const std::int64_t t = sync.t_ns;
  monitor_following_error(t, out);
  send_tpdo_on_sync(
      tpdo1_, tpdo1_syncs_,
      can::encode(can::DriveStatus{node_id(), statusword(), feedback_.position_actual_pu}), t, out);
  send_tpdo_on_sync(tpdo2_, tpdo2_syncs_,
                    can::encode(can::DriveVelocity{node_id(), feedback_.velocity_actual_pu_s,
                                                   feedback_.following_error_pu}),
                    t, out);
  if (state_machine_.state() == DriveState::kOperationEnabled && target_pending_) {
    demand_.csp_target_pu = static_cast<std::int32_t>(object_dictionary().get(target_));
    demand_.target_latched_ns = t;
    ++demand_.latched_target_count;
    target_pending_ = false;
  }
}

void DriveNode::send_tpdo_on_sync(const PdoParameters& pdo, unsigned& syncs,
                                  const can::CanFrame& frame, std::int64_t now_ns,
                                  FrameSink& out) noexcept {
  if (!operational()) return;
  if (++syncs < object_dictionary().get(pdo.transmission_type)) return;
  syncs = 0;
  emit_tpdo(pdo, frame, now_ns, out);
}

void DriveNode::monitor_following_error(std::int64_t now_ns, FrameSink& out) noexcept {
  const std::uint32_t window = object_dictionary().get(fe_window_);
  if (state_machine_.state() != DriveState::kOperationEnabled ||
      window == kFollowingErrorWindowOff || magnitude(feedback_.following_error_pu) <= window) {
    fe_exceeding_ = false;
    return;
  }
  if (!fe_exceeding_) {
    fe_exceeding_ = true;
    fe_exceeding_since_ns_ = now_ns;
  }
  const std::int64_t timeout_ns = local_clock().bus_ms_ns(object_dictionary().get(fe_timeout_ms_));
  if (now_ns - fe_exceeding_since_ns_ < timeout_ns) return;
  fe_exceeding_ = false;
  following_error_ = true;
  enter_fault(kEmcyFollowingError, now_ns, out, {});
}

std::int64_t DriveNode::next_profile_deadline_ns() const noexcept {
  const std::uint32_t timeout_ms = object_dictionary().get(rpdo1_.event_timer_ms);
  if (timeout_ms == 0 || state_machine_.state() != DriveState::kOperationEnabled) return kNever;
  return rpdo_watch_start_ns_ + local_clock().bus_ms_ns(timeout_ms);
}

void DriveNode::run_profile_deadline(std::int64_t due_ns, FrameSink& out) noexcept {
  // The only profile timer: the RPDO timeout, armed in operation enabled only.
  const DriveState before = state_machine_.state();
  state_machine_.quick_stop(quick_stop_option());
  state_changed(before, due_ns);
  raise_error(kEmcyRpdoTimeout, due_ns, out);
}

void DriveNode::on_nmt_transition(can::NmtState from, can::NmtState to, std::int64_t now_ns,
                                  FrameSink& out) noexcept {
  if (to == can::NmtState::kOperational) {
    tpdo1_syncs_ = tpdo2_syncs_ = 0;
    rpdo_watch_start_ns_ = now_ns;
    return;
  }
  if (from != can::NmtState::kOperational ||
      state_machine_.state() != DriveState::kOperationEnabled) {
    return;
  }
  // CiA 402 abort connection option code (0x6007): the master left operational.
  const DriveState before = state_machine_.state();
  switch (object_dictionary().get_numeric(abort_connection_option_)) {
    case 1:
      enter_fault(kEmcyCommunication, now_ns, out, {});
      return;
    case 2:
      state_machine_.disable_voltage();
      break;
    case 3:
      state_machine_.quick_stop(quick_stop_option());
      break;
    default:
      break;
  }
  state_changed(before, now_ns);
}

void DriveNode::on_reset_application(std::int64_t now_ns) noexcept {
  state_machine_.power_on();
  target_pending_ = false;
  following_error_ = false;
  fe_exceeding_ = false;
  demand_.csp_target_pu = feedback_.position_actual_pu;
  demand_.target_latched_ns = now_ns;
  state_changed(DriveState::kNotReadyToSwitchOn, now_ns);
}

void DriveNode::on_reset_communication(std::int64_t) noexcept { tpdo1_syncs_ = tpdo2_syncs_ = 0; }

void DriveNode::on_power_off() noexcept {
  state_machine_.power_off();
  target_pending_ = false;
  state_changed(DriveState::kNotReadyToSwitchOn, demand_.target_latched_ns);
}

std::uint32_t DriveNode::check_write(const ObjectEntry& entry, std::uint32_t value) noexcept {
  if (entry.index == 0x6060 && numeric_value(entry.type, value) != kModeCyclicSynchronousPosition) {
    return static_cast<std::uint32_t>(can::SdoAbortCode::kInvalidValue);  // CSP only
  }
  return SlaveNode::check_write(entry, value);
}

void DriveNode::after_write(const ObjectEntry& entry, std::int64_t now_ns,
                            FrameSink& out) noexcept {
  if (entry.index == 0x6040) {
    apply_controlword(static_cast<std::uint16_t>(entry.value), now_ns, out);
  } else if (entry.index == 0x607A) {
    target_pending_ = true;  // CSP: takes effect at the next SYNC, as from the RPDO
  } else if (entry.index == 0x605A) {
    demand_.quick_stop_option_code = quick_stop_option();
  }
  SlaveNode::after_write(entry, now_ns, out);
}

void DriveNode::before_read(ObjectEntry& entry, std::int64_t now_ns) noexcept {
  switch (entry.index) {
    case 0x6041:
      entry.value = statusword();
      break;
    case 0x6061:
      entry.value = object_dictionary().get(mode_);
      break;
    case 0x6064:
      entry.value = raw(feedback_.position_actual_pu);
      break;
    case 0x606C:
      entry.value = raw(feedback_.velocity_actual_pu_s);
      break;
    case 0x60F4:
      entry.value = raw(feedback_.following_error_pu);
      break;
    default:
      break;
  }
  SlaveNode::before_read(entry, now_ns);
}

bool DriveNode::transmission_type_supported(std::uint16_t comm_index,
                                            std::uint8_t type) const noexcept {
  if (comm_index == 0x1400) return type <= 240 || type >= 254;  // the target waits for SYNC
  return type >= 1 && type <= 240;
}

}  // namespace zenith::plant::canopen
