#include "controller/acu/acu_core.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "can_frames/frames/scaling.hpp"
#include "controller/kinematics/boresight.hpp"
#include "controller/mutation/mutant.hpp"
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
      supervisor_(config.supervision),
      tracker_(config.tracking),
      tracking_mode_(config.tracking.mode),
      tracking_enabled_(config.canopen.receiver.expected) {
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
    double beta_rad = master_.encoder_beta_rad(leg);
    if (mutant_active(Mutant::kEncoderSign) && leg == 2) beta_rad = -beta_rad;
    inputs_.beta[i].beta_rad = beta_rad + beta_half_lsb_rad_[leg];
    const auto& st = pdo.drive_status(leg).clock;
    alpha_valid = alpha_valid && st.count > 0 && st.t_ns >= sync_ns_;
    inputs_.alpha_actual_rad[i] = master_.drive_alpha_rad(leg);
    if (inputs_were_complete_) {
      inputs_complete_ns_ =
          std::max({inputs_complete_ns_, st.t_ns, pdo.drive_velocity(leg).clock.t_ns});
    }
  }
  inputs_.alpha_actual_valid = alpha_valid;
  if (mutant_active(Mutant::kEncodersSwapped)) std::swap(inputs_.beta[0], inputs_.beta[1]);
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
    case LoopAction::kTrackingMode:
      if (!tracking_enabled_) return refuse("kind: no tracking receiver configured");
      tracking_mode_ = command.tracking_mode;
      if (tracker_running_) tracker_.set_mode(tracking_mode_, sync_ns_);
      break;
    case LoopAction::kStop:
      if (phase_ == AcuPhase::kInit) return refuse("state: the network is not up yet");
      if (phase_ == AcuPhase::kFault) {
        // The faults stay latched: the drives go off, the reaction's frozen targets stay.
        reset_pending_ = false;
        master_.disable_drives(now_ns);
        applied_reaction_ = Reaction::kDisable;
        break;
      }
      if ((phase_ == AcuPhase::kStopped || phase_ == AcuPhase::kStandby) && !enabling_) break;
      stopping_ = true;
      disable_sent_ = false;
      enabling_ = false;
      stop_since_ns_ = now_ns;
      if (law_running_) {
        (void)law_.apply(PreparedCommand{ValidationResult::accept(), HoldCommand{}}, sync_ns_);
      }
      break;
    case LoopAction::kEnable:
      if (phase_ != AcuPhase::kStandby && phase_ != AcuPhase::kStopped) {
        return refuse("state: enable needs standby or stopped");
      }
      if (stopping_) return refuse("state: a stop is in progress");
      if (!begin_enable(now_ns)) return refuse("network: a node is faulted, drives not enabled");
      break;
    case LoopAction::kFaultReset:
      if (phase_ != AcuPhase::kFault) return refuse("state: no fault is latched");
      if (reset_pending_) return refuse("state: a fault reset is in progress");
      if ((acu_faults_ & kFaultForeignRpdo) != 0 &&
          now_ns - master_.foreign_rpdos().last_t_ns < kForeignRpdoQuietNs) {
        return refuse("network: another node sent on the drives' RPDO COB-IDs less than 1 s ago");
      }
      reset_enable_due_ = false;
      if (master_.drives_isolated()) {
        // NMT start first; the enable follows once their heartbeats say operational.
        master_.rejoin_drives();
        reset_enable_due_ = true;
      } else if (!master_.all_drives_enabled() && !master_.enable_drives(now_ns)) {
        // Drives in fault need their CiA 402 fault reset before the supervisor can see them
        // healthy; the enable sequence starts with it. The supervisor decides once they are up.
        return refuse("network: a node is faulted, drives cannot be reset");
      }
      reset_pending_ = true;
      reset_since_ns_ = now_ns;
      reset_failure_ = "";
      break;
  }
  ++counters_.commands_applied;
  return {};
}

bool AcuCore::begin_enable(std::int64_t now_ns) noexcept {
  if (!master_.enable_drives(now_ns)) return false;
  enabling_ = true;
  enable_since_ns_ = now_ns;
  law_running_ = false;
  phase_ = AcuPhase::kStandby;
  return true;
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
      if (!startup_failed_seen_) {
        startup_failed_seen_ = true;
        startup_failed_ns_ = now_ns;
      }
      // A node may come up late (power sequencing): start again after a pause.
      if (!shutdown_requested_ && now_ns - startup_failed_ns_ >= kStartupRetryNs) {
        startup_failed_seen_ = false;
        start(now_ns, out);
      }
      phase_ = AcuPhase::kInit;
      return;
    case MasterState::kOperational:
      startup_failed_seen_ = false;
      acu_faults_ &= ~kFaultStartupFailed;
      if (phase_ == AcuPhase::kInit) {
        phase_ = AcuPhase::kStandby;
        if (config_.loop.enable_on_start) (void)begin_enable(now_ns);
      }
      return;
    default:
      return;
  }
}

Reaction AcuCore::supervise() noexcept {
  SupervisionInputs& in = supervision_in_;
  fill_from_master(master_, config_.canopen.can.drive, in);
  in.t_ns = sync_ns_;
  in.beta_alpha_angle_rad = (!outputs_.flags.estimate_invalid && outputs_.alpha_estimate_valid)
                                ? great_circle_rad(outputs_.beta_estimate, outputs_.alpha_estimate)
                                : std::numeric_limits<double>::quiet_NaN();
  in.target_held_by_limits =
      law_running_ && (outputs_.flags.workspace_limited || outputs_.flags.joint_limited);
  for (unsigned i = 0; i < 3; ++i) in.target_rad[i] = outputs_.target_rad[i];
  return supervisor_.step(in);
}

Reaction AcuCore::reaction() const noexcept {
  Reaction r = supervisor_.reaction();
  // A drive that will not run stops the others: no motion on two legs of three.
  if ((acu_faults_ & kFaultDriveNotEnabled) != 0) r = std::max(r, Reaction::kQuickStop);
  if ((acu_faults_ & kFaultForeignRpdo) != 0) r = Reaction::kDisable;
  return r;
}

void AcuCore::react(Reaction reaction, std::int64_t now_ns) noexcept {
  if (reaction <= applied_reaction_) return;
  if (mutant_active(Mutant::kFaultNoStop)) return;
  if (reaction == Reaction::kQuickStop) master_.quick_stop_drives(now_ns);
  if (reaction == Reaction::kDisable) master_.disable_drives(now_ns);
  applied_reaction_ = reaction;
}

void AcuCore::follow_fault_reset(std::int64_t now_ns) noexcept {
  if (reset_enable_due_ && !master_.network_fault()) {
    reset_enable_due_ = !master_.enable_drives(now_ns);
  }
  if (!reset_enable_due_ && master_.all_drives_enabled()) {
    const ResetOutcome r = supervisor_.fault_reset();
    if (r == ResetOutcome::kAccepted) {
      reset_pending_ = false;
      acu_faults_ = 0;
      applied_reaction_ = Reaction::kNone;
      // Hold where the mount is now, not where the frozen targets or the old trajectory were.
      law_.reset(inputs_);
      law_.step(inputs_, outputs_);
      law_running_ = true;
      return;
    }
    reset_failure_ = to_string(r).data();
  }
  if (now_ns - reset_since_ns_ > 4 * config_.canopen.drive.state_timeout_ns) {
    reset_pending_ = false;
    reset_enable_due_ = false;
    if (*reset_failure_ == '\0') reset_failure_ = "drives did not reach operation enabled";
    // The reset enabled drives that the reaction had stopped: stop them again.
    const Reaction again = applied_reaction_;
    applied_reaction_ = Reaction::kNone;
    react(again, now_ns);
  }
}

void AcuCore::watch_foreign_rpdos() noexcept {
  const std::uint64_t frames = master_.foreign_rpdos().frames;
  if (frames == foreign_frames_seen_) return;
  foreign_frames_seen_ = frames;
  acu_faults_ |= kFaultForeignRpdo;
  if (reset_pending_) {
    // The other master is back: no reset while it commands the drives.
    reset_pending_ = false;
    reset_enable_due_ = false;
    reset_failure_ = "another node sent on the drives' RPDO COB-IDs";
    applied_reaction_ = Reaction::kNone;  // the reset enabled drives: apply the reaction again
  }
}

Vec2 AcuCore::track() noexcept {
  if (!tracking_enabled_) return Vec2::Zero();
  if (!tracker_running_) {
    // A fresh start on the pose the law was reset to: nothing from before the enable.
    tracker_.reset(sync_ns_);
    tracker_.set_mode(tracking_mode_, sync_ns_);
    tracker_out_ = {};
    tracker_running_ = true;
    return Vec2::Zero();
  }
  const canopen::ReceiverLink& rx = master_.receiver();
  const canopen::ReceiverSample& s = rx.sample();
  tracking::TrackerInputs in;
  in.sync_ns = law_step_sync_ns_;
  in.receiver = {s.received_ns, s.level_dbm, s.cn0_dbhz, s.locked && rx.alive(),
                 s.level_valid && rx.alive()};
  in.reference = outputs_.commanded.boresight;
  in.boresight = outputs_.beta_estimate;
  in.boresight_valid = !outputs_.flags.estimate_invalid;
  tracker_.step(in, tracker_out_);
  return tracker_out_.offset_rad;
}

void AcuCore::end_cycle(std::int64_t now_ns, canopen::FrameOutput& out) noexcept {
  ++counters_.cycles;
  target_sent_ = {};
  read_inputs();
  // Isolated drives (a second master) send no TPDOs: that is the reaction, not a timeout.
  if (!inputs_were_complete_ && master_.state() == canopen::MasterState::kOperational &&
      !master_.drives_isolated()) {
    ++counters_.input_timeouts;
  }
  watch_foreign_rpdos();
  follow_network(now_ns, out);

  if (shutdown_requested_ || master_.state() != canopen::MasterState::kOperational) {
    if (shut_down()) phase_ = AcuPhase::kStopped;
    master_.send_drive_rpdos(now_ns, out);
    return;
  }

  if (enabling_ && master_.all_drives_enabled()) {
    enabling_ = false;
    law_.reset(inputs_);
    law_running_ = true;
  } else if (enabling_ && now_ns - enable_since_ns_ > 4 * config_.canopen.drive.state_timeout_ns) {
    enabling_ = false;
    acu_faults_ |= kFaultDriveNotEnabled;
  }
  if (!law_running_) {  // the tracker restarts with the law; meanwhile it applies nothing
    tracker_running_ = false;
    tracker_out_ = {};
  }
  inputs_.reference_offset_rad = law_running_ ? track() : Vec2(Vec2::Zero());
  if (law_running_) {
    law_.step(inputs_, outputs_);
    law_step_sync_ns_ = inputs_.sync_ns;
  } else if (inputs_.alpha_actual_valid) {
    // Drives off: keep the law on the present pose, so that the estimates reach the telemetry
    // and an enable starts from where the mount is.
    law_.reset(inputs_);
    law_.step(inputs_, outputs_);
  }
  // Every operational cycle, drives on or off: a fault in standby blocks the next enable.
  (void)supervise();
  if (law_running_ && !stopping_ && !reset_pending_ && !master_.all_drives_enabled()) {
    acu_faults_ |= kFaultDriveNotEnabled;  // a drive left operation enabled by itself
  }
  if (reset_pending_) follow_fault_reset(now_ns);
  const Reaction effective = reaction();
  if ((acu_faults_ & kFaultForeignRpdo) != 0 && !reset_pending_) {
    // Another master commands the drives: disable voltage at once, then NMT stop to the drive
    // nodes (docs/decisions.md).
    master_.isolate_drives(now_ns);
  }

  if (effective != Reaction::kNone) {
    if (phase_ != AcuPhase::kFault) {
      phase_ = AcuPhase::kFault;
      stopping_ = false;
      enabling_ = false;
      applied_reaction_ = Reaction::kNone;
    }
    if (!reset_pending_) react(effective, now_ns);
    // Enabled drives (a hold) keep the last good targets; others refuse them.
    const auto& frozen = supervisor_.commanded_targets();
    JointAngles targets{frozen[0], frozen[1], frozen[2]};
    if (mutant_active(Mutant::kFaultNoStop)) targets = outputs_.target_rad;  // the law goes on
    send_targets(targets, now_ns);
  } else if (stopping_) {
    run_stopping(now_ns);
  } else if (law_running_) {
    send_targets(outputs_.target_rad, now_ns);
    const bool moving = outputs_.commanded.velocity_rad_s.norm() > 1e-9;
    phase_ = moving ? AcuPhase::kTracking : AcuPhase::kHolding;
  } else if (phase_ == AcuPhase::kFault) {
    phase_ = AcuPhase::kStandby;
  }
  master_.send_drive_rpdos(now_ns, out);
}

void AcuCore::run_stopping(std::int64_t now_ns) noexcept {
  if (law_running_ && !disable_sent_) {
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
