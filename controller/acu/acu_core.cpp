#include "controller/acu/acu_core.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "can_frames/frames/scaling.hpp"
#include "controller/kinematics/boresight.hpp"
#include "controller/supervision/canopen_inputs.hpp"

namespace zenith::ctl {
namespace {

canopen::MasterConfig loop_master_config(const AcuConfig& config) {
  canopen::MasterConfig m = config.canopen;
  // The ACU is the SYNC producer in both time modes (in virtual time the bus holds the clock
  // while the ACU computes, which is the lockstep), and sends its RPDOs once the targets of
  // the cycle are computed.
  m.cycle.produce_sync = true;
  m.cycle.rpdos_in_cycle = false;
  return m;
}

const AcuConfig& checked(const AcuConfig& config) {
  if (const std::string problem = validate(config); !problem.empty()) {
    throw std::invalid_argument(config.source + ": " + problem);
  }
  return config;
}

constexpr std::int64_t kStartupRetryNs = 2'000'000'000;

}  // namespace

AcuCore::AcuCore(const AcuConfig& config)
    : config_(checked(config)),
      master_(loop_master_config(config)),
      law_(config.control),
      supervisor_(config.supervision) {
  for (int leg = 0; leg < 3; ++leg) {
    // The encoders truncate (a count covers [n, n+1) LSB): the middle of the count is the
    // unbiased reading.
    beta_half_lsb_rad_[leg] =
        kPi / static_cast<double>(config.canopen.can.encoders[leg].counts_per_rev);
  }
  if (config.loop.initial_mode != law_.mode()) {
    (void)law_.command(ModeCommand{config.loop.initial_mode}, AcuState::kDisabled, 0);
  }
}

void AcuCore::start(std::int64_t now_ns, canopen::FrameOutput& out) noexcept {
  ++counters_.startup_attempts;
  phase_ = AcuPhase::kInit;
  (void)master_.start(now_ns, out);
}

void AcuCore::begin_cycle(std::int64_t sync_ns, canopen::FrameOutput& out) noexcept {
  sync_ns_ = sync_ns;
  master_.cycle(sync_ns, out);
}

bool AcuCore::inputs_complete() const noexcept {
  if (master_.state() != canopen::MasterState::kOperational &&
      master_.state() != canopen::MasterState::kShuttingDown) {
    return false;
  }
  const auto& pdo = master_.inputs();
  for (int leg = 0; leg < 3; ++leg) {
    const auto& s = pdo.drive_status(leg).clock;
    const auto& v = pdo.drive_velocity(leg).clock;
    if (s.count == 0 || s.t_ns < sync_ns_ || v.count == 0 || v.t_ns < sync_ns_) return false;
  }
  return true;
}

void AcuCore::read_inputs() noexcept {
  const auto& pdo = master_.inputs();
  inputs_.sync_ns = sync_ns_;
  inputs_were_complete_ = inputs_complete();
  inputs_complete_ns_ = sync_ns_;
  bool alpha_valid = true;
  for (int leg = 0; leg < 3; ++leg) {
    const auto i = static_cast<unsigned>(leg);
    const auto& enc = pdo.encoder(leg);
    inputs_.beta[i].valid = enc.clock.count > 0;
    inputs_.beta[i].receive_ns = enc.clock.t_ns;
    inputs_.beta[i].beta_rad = master_.encoder_beta_rad(leg) + beta_half_lsb_rad_[leg];
    const auto& st = pdo.drive_status(leg).clock;
    alpha_valid = alpha_valid && st.count > 0 && st.t_ns >= sync_ns_;
    inputs_.alpha_actual_rad[i] = master_.drive_alpha_rad(leg);
    if (inputs_were_complete_) {
      inputs_complete_ns_ =
          std::max({inputs_complete_ns_, st.t_ns, pdo.drive_velocity(leg).clock.t_ns});
    }
  }
  inputs_.alpha_actual_valid = alpha_valid;
}

CommandResult AcuCore::execute(LoopCommand& command, std::int64_t now_ns) noexcept {
  const auto refuse = [this](const char* why) {
    ++counters_.commands_refused;
    return CommandResult{CommandOutcome::kRefused, why};
  };
  const AcuState state = validation_state(phase_);
  switch (command.action) {
    case LoopAction::kLaw: {
      const bool mode_only = std::holds_alternative<ModeCommand>(command.prepared.action);
      if (!(state == AcuState::kOperational || (mode_only && state == AcuState::kDisabled)) ||
          stopping_) {
        return refuse("state: the ACU left the state the command was accepted in");
      }
      (void)law_.apply(std::move(command.prepared), sync_ns_);
      break;
    }
    case LoopAction::kStop:
      if (phase_ == AcuPhase::kInit) return refuse("state: the network is not up yet");
      if (phase_ == AcuPhase::kStopped || phase_ == AcuPhase::kStandby) {
        if (!enabling_) break;  // nothing moves: already stopped
      }
      stopping_ = true;
      disable_sent_ = false;
      enabling_ = false;
      stop_since_ns_ = now_ns;
      if (law_running_)
        (void)law_.apply(PreparedCommand{ValidationResult::accept(), HoldCommand{}}, sync_ns_);
      break;
    case LoopAction::kEnable:
      if (phase_ != AcuPhase::kStandby && phase_ != AcuPhase::kStopped) {
        return refuse("state: enable needs standby or stopped");
      }
      if (stopping_) return refuse("state: a stop is in progress");
      begin_enable(now_ns);
      break;
    case LoopAction::kFaultReset: {
      if (phase_ != AcuPhase::kFault) return refuse("state: no fault is latched");
      const ResetOutcome r = supervisor_.fault_reset();
      if (r != ResetOutcome::kAccepted) {
        ++counters_.commands_refused;
        return {CommandOutcome::kRefused, to_string(r).data()};
      }
      acu_faults_ = 0;
      begin_enable(now_ns);
      break;
    }
  }
  ++counters_.commands_applied;
  return {};
}

void AcuCore::begin_enable(std::int64_t now_ns) noexcept {
  enabling_ = master_.enable_drives(now_ns);
  enable_since_ns_ = now_ns;
  law_running_ = false;
  phase_ = AcuPhase::kStandby;
}

void AcuCore::request_shutdown(std::int64_t now_ns, canopen::FrameOutput& out) noexcept {
  if (shutdown_requested_) return;
  shutdown_requested_ = true;
  enabling_ = false;
  master_.shutdown(now_ns, canopen::NmtAfterShutdown::kPreOperational, out);
}

bool AcuCore::shut_down() const noexcept {
  const auto s = master_.state();
  return shutdown_requested_ &&
         (s == canopen::MasterState::kShutDown || s == canopen::MasterState::kIdle ||
          s == canopen::MasterState::kStartupFailed);
}

bool AcuCore::drives_at_standstill() const noexcept {
  const auto limit = config_.canopen.shutdown.standstill_velocity_pu_s;
  for (int leg = 0; leg < 3; ++leg) {
    const auto v = master_.inputs().drive_velocity(leg).velocity_actual_pu_s;
    if (v > limit || v < -limit) return false;
  }
  return true;
}

bool AcuCore::drives_power_off() const noexcept {
  for (int leg = 0; leg < 3; ++leg) {
    if (!master_.drive(leg).power_off()) return false;
  }
  return true;
}

void AcuCore::send_targets(const JointAngles& target_rad, std::int64_t now_ns) noexcept {
  for (int leg = 0; leg < 3; ++leg) {
    const auto i = static_cast<unsigned>(leg);
    target_sent_[i] = master_.set_target_rad(leg, target_rad[i], now_ns);
    if (target_sent_[i]) sent_target_rad_[i] = target_rad[i];
  }
}

void AcuCore::follow_network(std::int64_t now_ns, canopen::FrameOutput& out) noexcept {
  using canopen::MasterState;
  switch (master_.state()) {
    case MasterState::kStartupFailed:
      acu_faults_ |= kFaultStartupFailed;
      if (startup_failed_ns_ == 0) startup_failed_ns_ = now_ns;
      // A node may come up late (power sequencing): start again after a pause.
      if (!shutdown_requested_ && now_ns - startup_failed_ns_ >= kStartupRetryNs) {
        startup_failed_ns_ = 0;
        start(now_ns, out);
      }
      phase_ = AcuPhase::kInit;
      return;
    case MasterState::kOperational:
      startup_failed_ns_ = 0;
      acu_faults_ &= ~kFaultStartupFailed;
      if (phase_ == AcuPhase::kInit) {
        phase_ = AcuPhase::kStandby;
        if (config_.loop.enable_on_start) begin_enable(now_ns);
      }
      return;
    default:
      return;
  }
}

void AcuCore::end_cycle(std::int64_t now_ns, canopen::FrameOutput& out) noexcept {
  ++counters_.cycles;
  target_sent_ = {};
  read_inputs();
  if (!inputs_were_complete_ && master_.state() == canopen::MasterState::kOperational) {
    ++counters_.input_timeouts;
  }
  follow_network(now_ns, out);

  if (!shutdown_requested_ && master_.state() == canopen::MasterState::kOperational) {
    if (enabling_ && master_.all_drives_enabled()) {
      enabling_ = false;
      law_.reset(inputs_);
      law_running_ = true;
      phase_ = AcuPhase::kHolding;
    } else if (enabling_ &&
               now_ns - enable_since_ns_ > config_.canopen.drive.state_timeout_ns * 4) {
      enabling_ = false;
      acu_faults_ |= kFaultDriveNotEnabled;
      phase_ = AcuPhase::kFault;
    }
    if (stopping_) {
      run_stopping(now_ns);
    } else if (law_running_) {
      run_enabled(now_ns);
    } else if (inputs_.alpha_actual_valid) {
      // Drives off: keep the law on the present pose so that estimates reach the telemetry and
      // an enable starts from where the mount is.
      law_.reset(inputs_);
      law_.step(inputs_, outputs_);
    }
  } else if (shutdown_requested_) {
    phase_ = shut_down() ? AcuPhase::kStopped : phase_;
  }
  master_.send_drive_rpdos(now_ns, out);
}

void AcuCore::run_enabled(std::int64_t now_ns) noexcept {
  law_.step(inputs_, outputs_);

  SupervisionInputs& in = supervision_in_;
  fill_from_master(master_, config_.canopen.can.drive, in);
  in.t_ns = sync_ns_;
  in.beta_alpha_angle_rad = (!outputs_.flags.estimate_invalid && outputs_.alpha_estimate_valid)
                                ? great_circle_rad(outputs_.beta_estimate, outputs_.alpha_estimate)
                                : std::numeric_limits<double>::quiet_NaN();
  in.target_held_by_limits = outputs_.flags.workspace_limited || outputs_.flags.joint_limited;
  for (unsigned i = 0; i < 3; ++i) in.target_rad[i] = outputs_.target_rad[i];
  const Reaction reaction = supervisor_.step(in);

  if (phase_ != AcuPhase::kFault && !master_.all_drives_enabled()) {
    acu_faults_ |= kFaultDriveNotEnabled;  // a drive left operation enabled by itself
  }
  const bool fault = reaction != Reaction::kNone || acu_faults_ != 0;
  if (!fault) {
    send_targets(outputs_.target_rad, now_ns);
    const bool moving = outputs_.commanded.velocity_rad_s.norm() > 1e-9;
    phase_ = moving ? AcuPhase::kTracking : AcuPhase::kHolding;
    return;
  }
  if (phase_ != AcuPhase::kFault) {
    phase_ = AcuPhase::kFault;
    if (reaction == Reaction::kQuickStop) master_.quick_stop_drives(now_ns);
    if (reaction == Reaction::kDisable) master_.disable_drives(now_ns);
  } else if (reaction == Reaction::kQuickStop || reaction == Reaction::kDisable) {
    // Escalation while latched (a hold that became a quick stop).
    if (reaction == Reaction::kQuickStop) master_.quick_stop_drives(now_ns);
    if (reaction == Reaction::kDisable) master_.disable_drives(now_ns);
  }
  if (reaction == Reaction::kHold || reaction == Reaction::kNone) {
    const auto& frozen = supervisor_.commanded_targets();
    send_targets({frozen[0], frozen[1], frozen[2]}, now_ns);
  }
}

void AcuCore::run_stopping(std::int64_t now_ns) noexcept {
  if (law_running_ && !disable_sent_) {
    law_.step(inputs_, outputs_);
    send_targets(outputs_.target_rad, now_ns);
  }
  const bool timed_out = now_ns - stop_since_ns_ > config_.canopen.shutdown.standstill_timeout_ns;
  if (!disable_sent_ && (drives_at_standstill() || timed_out || !law_running_)) {
    master_.disable_drives(now_ns);
    disable_sent_ = true;
  }
  if (disable_sent_ && drives_power_off()) {
    stopping_ = false;
    law_running_ = false;
    phase_ = AcuPhase::kStopped;
  }
}

}  // namespace zenith::ctl
