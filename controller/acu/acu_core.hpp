// The ACU's cycle logic without I/O: the CANopen master, the control law and the supervision,
// and the state machine around them (init → standby → holding/tracking, fault, stopped). The
// loop (acu_loop.hpp) feeds it frames and time; after construction nothing here allocates.
//
// One cycle, at its deadline t (bus clock):
//   begin_cycle(t)   timeouts, drive sequences, SYNC out
//   on_frame(...)    until inputs_complete() (every drive TPDO of this SYNC) or the window ends
//   end_cycle(now)   commands due, estimate, tracker, control law, supervision, drive RPDOs out
// With a tracking receiver (canopen.receiver.expected) a Tracker runs beside the law: each cycle
// it takes the receiver's newest TPDO and the previous cycle's reference and β estimate, and its
// offset goes to the law (ControlInputs::reference_offset_rad). A lost receiver (no TPDO for
// receiver.lost_timeout_ms) is a signal without lock for the tracker, which holds, then decays
// to program track; it is no drive fault. Without a receiver the offset is zero.
// Between cycles every frame goes to on_frame (encoder samples, heartbeats, EMCY, SDO).
#pragma once

#include <array>
#include <cstdint>

#include "controller/acu/acu_phase.hpp"
#include "controller/acu/loop_command.hpp"
#include "controller/canopen/canopen_master.hpp"
#include "controller/config/acu_config.hpp"
#include "controller/control/control_law.hpp"
#include "controller/supervision/supervisor.hpp"
#include "controller/tracking/tracker.hpp"

namespace zenith::ctl {

enum class CommandOutcome : std::uint8_t { kApplied, kRefused };

struct CommandResult {
  CommandOutcome outcome = CommandOutcome::kApplied;
  const char* reason = "";  ///< static text; empty when applied
};

struct AcuCounters {
  std::uint64_t cycles = 0;
  std::uint64_t input_timeouts = 0;  ///< cycles computed without every drive TPDO of the SYNC
  std::uint64_t commands_applied = 0;
  std::uint64_t commands_refused = 0;
  std::uint64_t startup_attempts = 0;
};

/// A fault reset is refused while another node sent on the drives' RPDO COB-IDs this recently.
inline constexpr std::int64_t kForeignRpdoQuietNs = 1'000'000'000;

class AcuCore {
 public:
  /// Throws std::invalid_argument for a configuration validate() rejects.
  explicit AcuCore(const AcuConfig& config);

  void start(std::int64_t now_ns, canopen::FrameOutput& out) noexcept;
  void on_frame(const can::TimedFrame& frame, canopen::FrameOutput& out) noexcept {
    master_.on_frame(frame, out);
  }
  void begin_cycle(std::int64_t sync_ns, canopen::FrameOutput& out) noexcept;
  /// Every drive's TPDO1 and TPDO2 arrived since this cycle's SYNC (false before the network
  /// is operational: then the loop waits out the window).
  bool inputs_complete() const noexcept;
  void end_cycle(std::int64_t now_ns, canopen::FrameOutput& out) noexcept;

  /// Applies a command now (the loop calls it for commands due at this cycle, before
  /// end_cycle). Never allocates; may free a replaced program track.
  CommandResult execute(LoopCommand& command, std::int64_t now_ns) noexcept;

  /// Stops motion, disables the drives, puts the nodes to pre-operational; keep cycling until
  /// shut_down(). Before the network is up it abandons the start-up at once.
  void request_shutdown(std::int64_t now_ns, canopen::FrameOutput& out) noexcept;
  bool shutdown_requested() const noexcept { return shutdown_requested_; }
  bool shut_down() const noexcept;
  bool fault_reset_pending() const noexcept { return reset_pending_; }
  /// Why the last fault reset left the faults latched (a ResetOutcome name); "" if it cleared.
  const char* last_reset_failure() const noexcept { return reset_failure_; }

  AcuPhase phase() const noexcept { return phase_; }
  /// AcuStatus.faults: the supervisor's latched faults and the ACU's own bits.
  std::uint32_t faults() const noexcept { return supervisor_.active_faults() | acu_faults_; }
  /// The reaction in force: the supervisor's, raised by the ACU's own faults (a drive not
  /// enabled: quick stop; another master on the drives' RPDOs: disable).
  Reaction reaction() const noexcept;
  ControlMode mode() const noexcept { return law_.mode(); }
  std::int64_t sync_ns() const noexcept { return sync_ns_; }
  const ControlInputs& inputs() const noexcept { return inputs_; }
  const ControlOutputs& outputs() const noexcept { return outputs_; }
  /// Targets handed to the drives this cycle (valid where target_sent).
  const JointAngles& sent_target_rad() const noexcept { return sent_target_rad_; }
  const std::array<bool, 3>& target_sent() const noexcept { return target_sent_; }
  /// When the last drive TPDO of this SYNC arrived (sync_ns() if not all did).
  std::int64_t inputs_complete_ns() const noexcept { return inputs_complete_ns_; }
  bool inputs_were_complete() const noexcept { return inputs_were_complete_; }
  const canopen::CanopenMaster& master() const noexcept { return master_; }
  canopen::CanopenMaster& master() noexcept { return master_; }
  const Supervisor& supervisor() const noexcept { return supervisor_; }
  const ControlLaw& law() const noexcept { return law_; }
  /// Whether a Tracker runs (a receiver configured), and its outputs of this cycle (all zero,
  /// state program, while it does not run: drives off, or no receiver).
  bool tracking_enabled() const noexcept { return tracking_enabled_; }
  const tracking::Tracker& tracker() const noexcept { return tracker_; }
  const tracking::TrackerOutputs& tracker_outputs() const noexcept { return tracker_out_; }
  /// The tracking mode selected: configured, then as commanded (applied when the tracker runs).
  tracking::TrackingMode tracking_mode() const noexcept { return tracking_mode_; }
  const AcuConfig& config() const noexcept { return config_; }
  const AcuCounters& counters() const noexcept { return counters_; }

 private:
  void read_inputs() noexcept;
  /// The tracker's step on the previous cycle's law outputs; its offset for this cycle's law.
  Vec2 track() noexcept;
  void follow_network(std::int64_t now_ns, canopen::FrameOutput& out) noexcept;
  Reaction supervise() noexcept;
  void follow_fault_reset(std::int64_t now_ns) noexcept;
  void watch_foreign_rpdos() noexcept;
  void react(Reaction reaction, std::int64_t now_ns) noexcept;
  void run_stopping(std::int64_t now_ns) noexcept;
  bool begin_enable(std::int64_t now_ns) noexcept;
  void send_targets(const JointAngles& target_rad, std::int64_t now_ns) noexcept;
  bool drives_at_standstill() const noexcept;
  bool drives_power_off() const noexcept;

  AcuConfig config_;
  canopen::CanopenMaster master_;
  ControlLaw law_;
  Supervisor supervisor_;
  tracking::Tracker tracker_;
  tracking::TrackingMode tracking_mode_;  ///< configured, then as commanded
  tracking::TrackerOutputs tracker_out_{};
  bool tracking_enabled_ = false;
  bool tracker_running_ = false;       ///< reset since the law started running
  std::int64_t law_step_sync_ns_ = 0;  ///< SYNC of the law's last step (outputs_)
  double beta_half_lsb_rad_[3] = {};

  AcuPhase phase_ = AcuPhase::kInit;
  bool enabling_ = false;      ///< enable requested, waiting for operation enabled
  bool stopping_ = false;      ///< stop requested: hold, then disable
  bool disable_sent_ = false;  ///< stop: drives told to disable
  bool law_running_ = false;   ///< law reset on the present pose since the drives enabled
  bool shutdown_requested_ = false;
  std::int64_t stop_since_ns_ = 0;
  std::int64_t enable_since_ns_ = 0;
  std::int64_t startup_failed_ns_ = 0;
  bool startup_failed_seen_ = false;
  bool reset_pending_ = false;  ///< fault reset: drives being reset and enabled, then supervisor
  std::int64_t reset_since_ns_ = 0;
  const char* reset_failure_ = "";  ///< why the last fault reset did not clear the faults
  bool reset_enable_due_ = false;   ///< fault reset: enable once the isolated drives rejoined
  std::uint64_t foreign_frames_seen_ = 0;
  Reaction applied_reaction_ = Reaction::kNone;  ///< what was done to the drives in this fault
  std::uint32_t acu_faults_ = 0;

  std::int64_t sync_ns_ = 0;
  std::int64_t inputs_complete_ns_ = 0;
  bool inputs_were_complete_ = false;
  ControlInputs inputs_{};
  ControlOutputs outputs_{};
  SupervisionInputs supervision_in_{};
  JointAngles sent_target_rad_{};
  std::array<bool, 3> target_sent_{};
  AcuCounters counters_;
};

}  // namespace zenith::ctl
