// The ACU's CANopen master: start-up, node monitoring, process data and the drives' CiA 402
// sequences behind three calls. Pure logic: frames in (with receive timestamps, bus clock ns)
// through on_frame, time through cycle, frames out through a FrameOutput. After construction no
// call allocates or throws.
//
//   CanopenMaster master(config);            // throws std::invalid_argument for a bad config
//   master.start(now, out);                  // probe, reset, configure, NMT start
//   every frame:   master.on_frame(frame, out);
//   every 10 ms:   master.cycle(now, out);   // timeouts, drive sequences, RPDOs, then SYNC
//   master.enable_drives(now);  ...  master.set_target_pu(leg, pu, now);
//   master.shutdown(now, NmtAfterShutdown::kPreOperational, out);  // then keep cycling
#pragma once

#include <array>
#include <cstdint>

#include "can_frames/bus/can_frame.hpp"
#include "controller/canopen/drive_commander.hpp"
#include "controller/canopen/emcy_monitor.hpp"
#include "controller/canopen/events.hpp"
#include "controller/canopen/frame_output.hpp"
#include "controller/canopen/heartbeat_monitor.hpp"
#include "controller/canopen/master_config.hpp"
#include "controller/canopen/network_startup.hpp"
#include "controller/canopen/node_slots.hpp"
#include "controller/canopen/pdo_input.hpp"
#include "controller/canopen/pdo_output.hpp"
#include "controller/canopen/receiver_link.hpp"
#include "controller/canopen/shutdown_sequence.hpp"

namespace zenith::ctl::canopen {

enum class MasterState : std::uint8_t {
  kIdle,           ///< constructed; nothing sent
  kStartingUp,     ///< NetworkStartup running; SYNC produced
  kOperational,    ///< every node operational; RPDOs and SYNC each cycle
  kStartupFailed,  ///< startup_failure() says why; network left safe (no SYNC, no RPDO)
  kShuttingDown,   ///< ShutdownSequence running; RPDOs and SYNC continue
  kShutDown,       ///< nothing is sent any more; start() may begin again
};

std::string_view to_string(MasterState state) noexcept;

/// Frames by what they were. Nothing received goes uncounted.
struct MasterCounters {
  std::uint64_t rx_frames = 0;
  std::uint64_t rx_error_frames = 0;     ///< CAN error frames
  std::uint64_t rx_extended = 0;         ///< 29-bit identifiers (not CANopen)
  std::uint64_t rx_remote = 0;           ///< RTR frames
  std::uint64_t rx_invalid = 0;          ///< len > 8
  std::uint64_t rx_unknown_id = 0;       ///< no object of the node map (unknown node, unused PDO)
  std::uint64_t rx_wrong_length = 0;     ///< EMCY, heartbeat or PDO of another length
  std::uint64_t rx_bad_value = 0;        ///< heartbeat with a state CiA 301 does not define
  std::uint64_t rx_master_ids = 0;       ///< NMT, RPDO, SDO request: another master, or an echo
                                         ///< (RPDOs to our drives also in foreign_rpdos())
  std::uint64_t rx_sync = 0;             ///< SYNC: the plant's in lockstep, else another producer
  std::uint64_t rx_sdo_unsolicited = 0;  ///< SDO answers outside start-up
  std::uint64_t tx_frames = 0;
  std::uint64_t tx_failed = 0;  ///< FrameOutput::send refused
};

/// Frames on the drives' RPDO COB-IDs (RPDO1..4, 0x200/0x300/0x400/0x500 + drive node) that
/// reached on_frame. The master is the only producer of those PDOs (CiA 301), and the caller
/// passes it no frame of its own (the ACU drops its own echoes first): each is another node
/// commanding the drives, a second master.
struct ForeignRpdos {
  std::uint64_t frames = 0;
  std::uint32_t first_cob_id = 0, last_cob_id = 0;
  std::int64_t first_t_ns = 0, last_t_ns = 0;
};

class CanopenMaster {
 public:
  explicit CanopenMaster(const MasterConfig& config);
  CanopenMaster(const CanopenMaster&) = delete;
  CanopenMaster& operator=(const CanopenMaster&) = delete;

  /// Begins the start-up (from kIdle, kStartupFailed or kShutDown; false otherwise).
  bool start(std::int64_t now_ns, FrameOutput& out) noexcept;
  /// Every received frame, in order, with its receive timestamp.
  void on_frame(const can::TimedFrame& frame, FrameOutput& out) noexcept;
  /// Once per cycle: start-up and SDO timeouts, heartbeat consumer, drive sequences, then the
  /// RPDO of every drive whose state is known, then SYNC (when CycleConfig::produce_sync).
  void cycle(std::int64_t now_ns, FrameOutput& out) noexcept;

  /// All three drives through their enable sequence (fault reset included). False unless
  /// operational without a node fault.
  bool enable_drives(std::int64_t now_ns) noexcept;
  void disable_drives(std::int64_t now_ns) noexcept;
  void quick_stop_drives(std::int64_t now_ns) noexcept;
  /// A drive target for the next RPDOs; false unless that drive is enabled (see DriveCommander).
  bool set_target_pu(int leg_index, std::int32_t target_pu, std::int64_t now_ns) noexcept;
  bool set_target_rad(int leg_index, double alpha_rad, std::int64_t now_ns) noexcept;
  /// Against a second master on the drives' RPDOs: disable voltage to every drive at once, and
  /// from the next cycle (once that RPDO is out) NMT stop to the drive nodes, so that they
  /// process nobody's PDO or SDO. NMT stop again whenever a drive reports operational
  /// meanwhile. enable_drives refuses until rejoin_drives.
  void isolate_drives(std::int64_t now_ns) noexcept;
  /// NMT start to the drive nodes at the next cycle; enable_drives works again once their
  /// heartbeats say operational (network_fault() false).
  void rejoin_drives() noexcept;
  bool drives_isolated() const noexcept { return isolated_; }
  /// The RPDO of every drive whose state is known (drive sequences advanced with the latest
  /// statusword), when operational or shutting down; for CycleConfig::rpdos_in_cycle = false.
  void send_drive_rpdos(std::int64_t now_ns, FrameOutput& out) noexcept;
  /// Stops motion, disables every drive, then the NMT command; keep calling cycle until
  /// state() is kShutDown. Before the network is operational: abandons the start-up at once.
  void shutdown(std::int64_t now_ns, NmtAfterShutdown after, FrameOutput& out) noexcept;

  MasterState state() const noexcept { return state_; }
  bool all_drives_enabled() const noexcept;
  /// A node lost, rebooted or out of operational while the network should run.
  bool network_fault() const noexcept;
  const StartupFailure& startup_failure() const noexcept { return startup_.failure(); }

  const NodeSlots& nodes() const noexcept { return slots_; }
  const NetworkStartup& startup() const noexcept { return startup_; }
  const PdoInput& inputs() const noexcept { return pdo_; }
  /// The tracking receiver, when MasterConfig::receiver.expected (receiver_link.hpp).
  const ReceiverLink& receiver() const noexcept { return receiver_; }
  const DriveCommander& drive(int leg_index) const noexcept {
    return drives_[static_cast<unsigned>(leg_index)];
  }
  const HeartbeatMonitor& heartbeats() const noexcept { return heartbeats_; }
  const EmcyMonitor& emcys() const noexcept { return emcys_; }
  const ShutdownSequence& shutdown_sequence() const noexcept { return shutdown_; }
  const SyncProducer& sync() const noexcept { return sync_; }
  const MasterCounters& counters() const noexcept { return counters_; }
  const ForeignRpdos& foreign_rpdos() const noexcept { return foreign_rpdos_; }
  EventLog& events() noexcept { return events_; }
  const EventLog& events() const noexcept { return events_; }

  /// β of encoder leg from its latest sample (scaling of MasterConfig::can).
  double encoder_beta_rad(int leg_index) const noexcept;
  /// α of drive leg from its latest position actual.
  double drive_alpha_rad(int leg_index) const noexcept;

 private:
  void on_heartbeat(int slot, const can::TimedFrame& frame, FrameOutput& out) noexcept;
  void on_foreign_rpdo(const can::TimedFrame& frame) noexcept;
  void follow_startup() noexcept;
  bool node_faulted(int slot) const noexcept;
  void react_to_node_faults(std::int64_t now_ns) noexcept;
  void send_rpdos(std::int64_t now_ns, FrameOutput& out) noexcept;
  void send_isolation_nmt(std::int64_t now_ns, FrameOutput& out) noexcept;

  MasterConfig config_;
  NodeSlots slots_;
  EventLog events_;
  HeartbeatMonitor heartbeats_;
  EmcyMonitor emcys_;
  PdoInput pdo_;
  ReceiverLink receiver_;
  NetworkStartup startup_;
  DriveCommanders drives_;
  ShutdownSequence shutdown_;
  SyncProducer sync_;
  MasterCounters counters_;
  ForeignRpdos foreign_rpdos_;
  MasterState state_ = MasterState::kIdle;
  std::array<bool, kNodeCount> unexpected_state_{};
  bool fault_reacted_ = false;
  // isolate_drives / rejoin_drives
  bool isolated_ = false;
  bool nmt_stop_sent_ = false;
  bool nmt_start_due_ = false;
  std::int64_t isolated_ns_ = 0;
};

}  // namespace zenith::ctl::canopen
