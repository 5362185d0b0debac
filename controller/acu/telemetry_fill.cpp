#include "controller/acu/telemetry_fill.hpp"

#include <fmt/format.h>

#include <cstdio>

#include "controller/control/site_frame.hpp"
#include "controller/control/site_tangent.hpp"
#include "controller/mutation/mutant.hpp"

namespace zenith::ctl {
namespace {

// The controller's enums carried as numbers are the contract's codes (tools/dds/contract/acu.idl;
// the CiA 402 state is the contract's own enumeration).
static_assert(static_cast<int>(Reaction::kNone) == zenith_acu_kReactionNone &&
              static_cast<int>(Reaction::kHold) == zenith_acu_kReactionHold &&
              static_cast<int>(Reaction::kQuickStop) == zenith_acu_kReactionQuickStop &&
              static_cast<int>(Reaction::kDisable) == zenith_acu_kReactionDisable);
static_assert(static_cast<int>(TrajectoryKind::kHold) == zenith_acu_kTrajectoryHold &&
              static_cast<int>(TrajectoryKind::kPointTo) == zenith_acu_kTrajectoryPointTo &&
              static_cast<int>(TrajectoryKind::kStow) == zenith_acu_kTrajectoryStow &&
              static_cast<int>(TrajectoryKind::kProgramTrack) ==
                  zenith_acu_kTrajectoryProgramTrack);
static_assert(
    fault_bit(FaultCode::kEncoderFramesMissing) == zenith_acu_kFaultEncoderFramesMissing &&
    fault_bit(FaultCode::kEncoderLost) == zenith_acu_kFaultEncoderLost &&
    fault_bit(FaultCode::kHeartbeatLost) == zenith_acu_kFaultHeartbeatLost &&
    fault_bit(FaultCode::kDriveFault) == zenith_acu_kFaultDriveFault &&
    fault_bit(FaultCode::kEmcyError) == zenith_acu_kFaultEmcyError &&
    fault_bit(FaultCode::kBetaAlphaInconsistent) == zenith_acu_kFaultBetaAlphaInconsistent &&
    fault_bit(FaultCode::kFollowingError) == zenith_acu_kFaultFollowingError &&
    fault_bit(FaultCode::kCommandLimited) == zenith_acu_kFaultCommandLimited && kFaultCount == 8);
static_assert(kFaultStartupFailed == zenith_acu_kFaultStartupFailed &&
              kFaultDriveNotEnabled == zenith_acu_kFaultDriveNotEnabled &&
              kFaultForeignRpdo == zenith_acu_kFaultForeignRpdo);

using tracking::TrackingMode;
using tracking::TrackingState;
static_assert(static_cast<int>(TrackingMode::kProgram) == zenith_acu_kTrackingProgram &&
              static_cast<int>(TrackingMode::kConicalScan) == zenith_acu_kTrackingConical &&
              static_cast<int>(TrackingMode::kCrossScan) == zenith_acu_kTrackingCross &&
              static_cast<int>(TrackingMode::kStepTrack) == zenith_acu_kTrackingStep);
static_assert(static_cast<int>(TrackingState::kProgram) == zenith_acu_kTrackingStateProgram &&
              static_cast<int>(TrackingState::kAcquiring) == zenith_acu_kTrackingStateAcquiring &&
              static_cast<int>(TrackingState::kTracking) == zenith_acu_kTrackingStateTracking &&
              static_cast<int>(TrackingState::kHolding) == zenith_acu_kTrackingStateHolding &&
              static_cast<int>(TrackingState::kDecaying) == zenith_acu_kTrackingStateDecaying &&
              static_cast<int>(TrackingState::kSearching) == zenith_acu_kTrackingStateSearching);

void put3(double (&dst)[3], const Vec3& v) noexcept {
  for (int i = 0; i < 3; ++i) dst[i] = v[i];
}

// The tracker's outputs and the receiver's newest sample; its tangent-plane offsets (at the
// reference r, mount frame) as the site's cross-elevation and elevation at r's site direction.
void fill_tracking(const AcuCore& core, AcuTelemetrySample& t) noexcept {
  const tracking::TrackerOutputs& tr = core.tracker_outputs();
  t.tracking_mode = static_cast<std::uint8_t>(core.tracking_mode());
  t.tracking_state = static_cast<std::uint8_t>(tr.state);
  t.tracking_estimates = tr.estimates;
  const canopen::ReceiverLink& rx = core.master().receiver();
  t.receiver_level_dbm = rx.sample().level_dbm;
  t.receiver_cn0_dbhz = rx.sample().cn0_dbhz;
  t.receiver_locked = rx.sample().locked && rx.alive();  // as the tracker is given it
  t.receiver_received_ns = rx.sample().received_ns;
  Vec2 offset_rad = Vec2::Zero(), correction_rad = Vec2::Zero();
  if (core.tracking_enabled()) {
    const Eigen::Matrix2d to_site = site_axes_from_mount_tangent(
        core.config().control.alignment, core.outputs().commanded.boresight);
    offset_rad = to_site * tr.estimated_offset_rad;
    correction_rad = to_site * tr.correction_rad;
  }
  t.tracking_offset_xel_deg = rad_to_deg(offset_rad[0]);
  t.tracking_offset_el_deg = rad_to_deg(offset_rad[1]);
  t.tracking_correction_xel_deg = rad_to_deg(correction_rad[0]);
  t.tracking_correction_el_deg = rad_to_deg(correction_rad[1]);
}

}  // namespace

std::uint32_t control_flag_bits(const ControlFlags& f) noexcept {
  return (f.rate_limited ? 1u : 0u) | (f.accel_limited ? 2u : 0u) |
         (f.workspace_limited ? 4u : 0u) | (f.joint_limited ? 8u : 0u) |
         (f.integrator_clamped ? 16u : 0u) | (f.estimate_invalid ? 32u : 0u) |
         (f.estimate_fallback ? 64u : 0u);
}

std::uint8_t phase_code(AcuPhase phase) noexcept {
  switch (phase) {
    case AcuPhase::kInit:
      return zenith_acu_kStateInit;
    case AcuPhase::kStandby:
      return zenith_acu_kStateStandby;
    case AcuPhase::kTracking:
      return zenith_acu_kStateTracking;
    case AcuPhase::kHolding:
      return zenith_acu_kStateHolding;
    case AcuPhase::kFault:
      return zenith_acu_kStateFault;
    case AcuPhase::kStopped:
      return zenith_acu_kStateStopped;
  }
  return zenith_acu_kStateFault;
}

void fill_telemetry(const AcuCore& core, const CycleFigures& timing, const LoopCounters& counters,
                    AcuTelemetrySample& t) noexcept {
  const ControlOutputs& o = core.outputs();
  const ControlInputs& in = core.inputs();
  const auto& master = core.master();
  const auto& pdo = master.inputs();
  t.cycle = counters.cycle;
  t.t_ns = core.sync_ns();
  t.state = phase_code(core.phase());
  t.mode = core.mode() == ControlMode::kJoint ? zenith_acu_kModeJoint : zenith_acu_kModeWorkspace;
  t.trajectory = static_cast<std::uint8_t>(o.trajectory);
  put3(t.commanded_boresight, o.commanded.boresight);
  const SitePointing site =
      site_pointing_from_mount(core.config().control.alignment, o.commanded.boresight);
  t.commanded_az_deg = rad_to_deg(site.az_rad);
  t.commanded_el_deg = rad_to_deg(site.el_rad);
  put3(t.beta_estimate, o.beta_estimate);
  t.beta_estimate_valid = !o.flags.estimate_invalid;
  if (t.beta_estimate_valid) {
    const SitePointing est = site_pointing_from_mount(
        core.config().control.alignment,
        mutant_active(Mutant::kPositionIsCommand) ? o.commanded.boresight : o.beta_estimate);
    t.estimated_az_deg = rad_to_deg(est.az_rad);
    t.estimated_el_deg = rad_to_deg(est.el_rad);
  }
  put3(t.alpha_estimate, o.alpha_estimate);
  t.alpha_estimate_valid = o.alpha_estimate_valid;
  put3(t.target_boresight, o.target_boresight);
  t.pointing_error_deg[0] = rad_to_deg(o.pointing_error_rad[0]);
  t.pointing_error_deg[1] = rad_to_deg(o.pointing_error_rad[1]);
  t.pointing_error_norm_deg = rad_to_deg(o.pointing_error_rad.norm());
  t.correction_deg[0] = rad_to_deg(o.correction_rad[0]);
  t.correction_deg[1] = rad_to_deg(o.correction_rad[1]);
  t.integrator_deg[0] = rad_to_deg(o.integrator_rad[0]);
  t.integrator_deg[1] = rad_to_deg(o.integrator_rad[1]);
  const auto& drive_scaling = core.config().canopen.can.drive;
  for (int leg = 0; leg < 3; ++leg) {
    const auto i = static_cast<unsigned>(leg);
    t.target_rad[i] = core.sent_target_rad()[i];
    t.target_sent[i] = core.target_sent()[i];
    t.alpha_rad[i] = in.alpha_actual_rad[i];
    t.beta_rad[i] = in.beta[i].beta_rad;
    t.beta_receive_ns[i] = in.beta[i].receive_ns;
    t.beta_at_sync_rad[i] = o.beta_at_sync_rad[i];
    t.drive_state[i] = static_cast<std::uint8_t>(master.drive(leg).state());
    t.statusword[i] = pdo.drive_status(leg).statusword;
    t.controlword[i] = master.drive(leg).controlword();
    t.following_error_rad[i] =
        can::drive_pu_to_rad(drive_scaling, pdo.drive_velocity(leg).following_error_pu);
  }
  t.beta_age_ns = o.beta_age_ns;
  t.faults = core.faults();
  t.reaction = static_cast<std::uint8_t>(core.reaction());
  t.control_flags = control_flag_bits(o.flags);
  t.wake_latency_ns = timing.wake_latency_ns;
  t.compute_ns = timing.compute_ns;
  t.period_ns = timing.period_ns;
  t.input_wait_ns = core.inputs_complete_ns() - core.sync_ns();
  t.overrun = timing.overrun;
  t.overruns = counters.overruns;
  t.skipped_cycles = counters.skipped_cycles;
  t.inputs_complete = core.inputs_were_complete();
  const auto& mc = master.counters();
  t.rx_frames = counters.rx_frames;
  t.tx_frames = counters.tx_frames;
  t.tx_failed = counters.tx_failed + mc.tx_failed;
  t.rx_ignored = mc.rx_unknown_id + mc.rx_wrong_length + mc.rx_master_ids + mc.rx_invalid +
                 mc.rx_bad_value + mc.rx_extended + mc.rx_remote;
  t.input_timeouts = core.counters().input_timeouts;
  t.telemetry_dropped = counters.telemetry_dropped;
  t.page_faults = counters.page_faults;
  t.sync_bus_ns = counters.sync_bus_ns;
  t.commands_applied = core.counters().commands_applied;
  t.events = master.events().total();
  t.sync_late = counters.sync_late;
  t.foreign_rpdo_frames = master.foreign_rpdos().frames;
  t.foreign_rpdo_cob_id = master.foreign_rpdos().last_cob_id;
  t.tx_waiting = counters.tx_waiting;
  t.tx_superseded = counters.tx_superseded;
  t.tx_aborted = counters.tx_aborted;
  t.tx_echo_lost = counters.tx_echo_lost;
  fill_tracking(core, t);
}

void fill_status(const AcuCore& core, const LoopCounters& counters, AcuStatusSample& s) noexcept {
  s.t_ns = core.sync_ns();
  s.cycle = counters.cycle;
  s.sync_late = counters.sync_late;
  s.foreign_rpdo_cob_id = core.master().foreign_rpdos().last_cob_id;
  s.state = phase_code(core.phase());
  s.mode = core.mode() == ControlMode::kJoint ? zenith_acu_kModeJoint : zenith_acu_kModeWorkspace;
  s.faults = core.faults();
  s.reaction = static_cast<std::uint8_t>(core.reaction());
  char names[sizeof(s.detail) - 16];
  fault_mask_text(s.faults, names, sizeof(names));
  const std::string_view phase = to_string(core.phase());
  const char* reset = core.last_reset_failure();
  // format_to_n writes into the fixed array (no allocation) and truncates.
  char other[48] = "";
  if ((s.faults & kFaultForeignRpdo) != 0) {
    const auto o =
        fmt::format_to_n(other, sizeof(other) - 1, "; another node on RPDO COB-ID 0x{:03X}",
                         core.master().foreign_rpdos().last_cob_id);
    *o.out = '\0';
  }
  const auto r =
      fmt::format_to_n(s.detail, sizeof(s.detail) - 1, "{}{}{}{}{}{}", phase, names[0] ? ": " : "",
                       names, other, reset[0] ? "; reset refused: " : "", reset);
  *r.out = '\0';
}

}  // namespace zenith::ctl
