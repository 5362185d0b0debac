#include "controller/canopen/canopen_master.hpp"

#include <stdexcept>
#include <string>

#include "can_frames/frames/canopen_ids.hpp"
#include "can_frames/frames/emcy.hpp"
#include "can_frames/frames/nmt.hpp"
#include "can_frames/frames/scaling.hpp"

namespace zenith::ctl::canopen {
namespace {

constexpr std::uint16_t kFcTpdo3 = 0x380;
constexpr std::uint16_t kFcTpdo4 = 0x480;
constexpr std::uint16_t kFcRpdo2 = 0x300;
constexpr std::uint16_t kFcRpdo3 = 0x400;
constexpr std::uint16_t kFcRpdo4 = 0x500;

/// Counts what the master sends through the caller's output.
class CountingOutput final : public FrameOutput {
 public:
  CountingOutput(FrameOutput& inner, MasterCounters& counters) noexcept
      : inner_(inner), counters_(counters) {}
  bool send(const can::CanFrame& frame) noexcept override {
    if (inner_.send(frame)) {
      ++counters_.tx_frames;
      return true;
    }
    ++counters_.tx_failed;
    return false;
  }

 private:
  FrameOutput& inner_;
  MasterCounters& counters_;
};

const MasterConfig& checked(const MasterConfig& config) {
  if (std::string e = validate(config); !e.empty()) throw std::invalid_argument(e);
  return config;
}

DriveCommanders make_drives(const NodeSlots& slots, const DriveCommanderConfig& config,
                            EventLog& events) noexcept {
  return {DriveCommander(slots[drive_slot(0)].node_id, config, events),
          DriveCommander(slots[drive_slot(1)].node_id, config, events),
          DriveCommander(slots[drive_slot(2)].node_id, config, events)};
}

}  // namespace

std::string_view to_string(MasterState state) noexcept {
  switch (state) {
    case MasterState::kIdle:
      return "idle";
    case MasterState::kStartingUp:
      return "starting_up";
    case MasterState::kOperational:
      return "operational";
    case MasterState::kStartupFailed:
      return "startup_failed";
    case MasterState::kShuttingDown:
      return "shutting_down";
    case MasterState::kShutDown:
      return "shut_down";
  }
  return "unknown";
}

CanopenMaster::CanopenMaster(const MasterConfig& config)
    : config_(checked(config)),
      slots_(config_.can.nodes),
      heartbeats_(slots_, events_),
      emcys_(slots_, events_),
      pdo_(slots_, events_, config_.cycle.pdo_missing_limit_cycles),
      receiver_(config_.receiver, config_.can.nodes.receiver_node, events_),
      startup_(slots_, config_, heartbeats_, events_),
      drives_(make_drives(slots_, config_.drive, events_)),
      shutdown_(config_.shutdown, config_.cycle.pdo_missing_limit_cycles, slots_, events_),
      sync_(config_.cycle.sync_counter_overflow) {}

bool CanopenMaster::start(std::int64_t now_ns, FrameOutput& out) noexcept {
  if (state_ != MasterState::kIdle && state_ != MasterState::kStartupFailed &&
      state_ != MasterState::kShutDown) {
    return false;
  }
  CountingOutput o(out, counters_);
  heartbeats_.reset();
  emcys_.reset();
  pdo_.reset();
  for (DriveCommander& d : drives_) d.reset();
  sync_.restart();
  unexpected_state_ = {};
  fault_reacted_ = false;
  isolated_ = nmt_stop_sent_ = nmt_start_due_ = false;
  state_ = MasterState::kStartingUp;
  startup_.begin(now_ns, o);
  receiver_.start(now_ns, o);  // beside the start-up, which does not wait for it
  return true;
}

void CanopenMaster::follow_startup() noexcept {
  if (state_ != MasterState::kStartingUp) return;
  if (startup_.phase() == StartupPhase::kComplete) state_ = MasterState::kOperational;
  if (startup_.phase() == StartupPhase::kFailed) state_ = MasterState::kStartupFailed;
}

void CanopenMaster::on_frame(const can::TimedFrame& timed, FrameOutput& out) noexcept {
  ++counters_.rx_frames;
  const can::CanFrame& f = timed.frame;
  if ((f.flags & can::kFlagError) != 0) {
    ++counters_.rx_error_frames;
    return;
  }
  if ((f.flags & can::kFlagExtended) != 0) {
    ++counters_.rx_extended;
    return;
  }
  if (!can::is_valid(f)) {
    ++counters_.rx_invalid;
    return;
  }
  if ((f.flags & can::kFlagRtr) != 0) {
    ++counters_.rx_remote;
    return;
  }
  if (f.id == can::kIdNmt) {
    ++counters_.rx_master_ids;
    return;
  }
  if (CountingOutput ro(out, counters_); receiver_.on_frame(timed, ro)) return;
  if (f.id == can::kIdSync) {
    ++counters_.rx_sync;
    return;
  }
  CountingOutput o(out, counters_);
  const std::uint16_t fc = can::function_code_of(f.id);
  switch (fc) {
    case can::kIdTpdo1Base:
    case can::kIdTpdo2Base:
    case kFcTpdo3:
    case kFcTpdo4:
      switch (pdo_.on_frame(timed)) {
        case PdoVerdict::kWrongLength:
          ++counters_.rx_wrong_length;
          break;
        case PdoVerdict::kUnknownNode:
        case PdoVerdict::kUnmapped:
          ++counters_.rx_unknown_id;
          break;
        default:
          break;
      }
      return;
    case can::kIdRpdo1Base:
    case kFcRpdo2:
    case kFcRpdo3:
    case kFcRpdo4:
      ++counters_.rx_master_ids;
      on_foreign_rpdo(timed);
      return;
    case can::kIdSdoClientToServerBase:
      ++counters_.rx_master_ids;
      return;
    default:
      break;
  }
  const int slot = slots_.slot_of(can::node_of(f.id));
  if (slot < 0) {
    ++counters_.rx_unknown_id;
    return;
  }
  switch (fc) {
    case can::kIdEmcyBase: {
      can::Emergency emcy;
      if (can::decode(f, emcy).ok()) {
        emcys_.on_emcy(slot, emcy, timed.t_ns);
      } else {
        ++counters_.rx_wrong_length;
      }
      return;
    }
    case can::kIdSdoServerToClientBase:
      if (state_ == MasterState::kStartingUp || state_ == MasterState::kStartupFailed) {
        startup_.on_sdo_frame(slot, timed, o);
        follow_startup();
      } else {
        ++counters_.rx_sdo_unsolicited;
      }
      return;
    case can::kIdHeartbeatBase:
      on_heartbeat(slot, timed, o);
      return;
    default:
      ++counters_.rx_unknown_id;
      return;
  }
}

void CanopenMaster::on_heartbeat(int slot, const can::TimedFrame& timed,
                                 FrameOutput& out) noexcept {
  can::Heartbeat hb;
  const can::DecodeResult r = can::decode(timed.frame, hb);
  if (!r.ok()) {
    if (r.status == can::DecodeStatus::kBadValue) {
      ++counters_.rx_bad_value;
    } else {
      ++counters_.rx_wrong_length;
    }
    return;
  }
  const std::uint8_t node = slots_[slot].node_id;
  if (heartbeats_.on_heartbeat(slot, hb.state, timed.t_ns)) {
    switch (state_) {
      case MasterState::kStartingUp:
        startup_.on_boot_up(slot, timed.t_ns, out);
        follow_startup();
        break;
      case MasterState::kOperational:
      case MasterState::kShuttingDown:
        events_.push(EventKind::kNodeRebooted, node, timed.t_ns);
        break;
      default:
        events_.push(EventKind::kBootUp, node, timed.t_ns);
        break;
    }
    return;
  }
  if (isolated_ && slots_[slot].kind == NodeKind::kDrive) {
    // Out of operational on purpose; back in (someone started it): stop it again.
    if (hb.state == can::NmtState::kOperational) nmt_stop_sent_ = false;
    return;
  }
  auto& reported = unexpected_state_[static_cast<unsigned>(slot)];
  if (hb.state == can::NmtState::kOperational) {
    reported = false;
  } else if (state_ == MasterState::kOperational && !reported) {
    reported = true;
    events_.push(EventKind::kNmtStateUnexpected, node, timed.t_ns,
                 static_cast<std::uint32_t>(hb.state),
                 static_cast<std::int64_t>(can::NmtState::kOperational));
  }
}

void CanopenMaster::on_foreign_rpdo(const can::TimedFrame& timed) noexcept {
  const int slot = slots_.slot_of(can::node_of(timed.frame.id));
  if (slot < 0 || slots_[slot].kind != NodeKind::kDrive) return;
  ForeignRpdos& f = foreign_rpdos_;
  const std::uint32_t cob_id = timed.frame.id;
  if (f.frames == 0) {
    f.first_cob_id = cob_id;
    f.first_t_ns = timed.t_ns;
  }
  // One event per identifier change: a flood of them would overwrite the rest of the log.
  if (f.frames == 0 || cob_id != f.last_cob_id) {
    events_.push(EventKind::kForeignRpdo, slots_[slot].node_id, timed.t_ns, cob_id);
  }
  ++f.frames;
  f.last_cob_id = cob_id;
  f.last_t_ns = timed.t_ns;
}

bool CanopenMaster::node_faulted(int slot) const noexcept {
  const HeartbeatStatus& h = heartbeats_.status(slot);
  return h.lost || h.state != can::NmtState::kOperational;
}

bool CanopenMaster::network_fault() const noexcept {
  if (state_ != MasterState::kOperational && state_ != MasterState::kShuttingDown) return false;
  for (int s = 0; s < kNodeCount; ++s) {
    if (node_faulted(s)) return true;
  }
  return false;
}

void CanopenMaster::react_to_node_faults(std::int64_t now_ns) noexcept {
  if (isolated_) return;  // the drives are disabled and stopped already
  int first = -1;
  for (int s = 0; s < kNodeCount && first < 0; ++s) {
    if (node_faulted(s)) first = s;
  }
  if (first < 0) {
    fault_reacted_ = false;
    return;
  }
  if (fault_reacted_) return;
  fault_reacted_ = true;
  events_.push(EventKind::kNodeFaultReaction, slots_[first].node_id, now_ns,
               static_cast<std::uint32_t>(config_.node_fault_reaction));
  if (config_.node_fault_reaction != NodeFaultReaction::kQuickStopDrives) return;
  for (DriveCommander& d : drives_) {
    if (d.enabled() || d.goal() == DriveGoal::kEnabled) d.quick_stop(now_ns);
  }
}

void CanopenMaster::send_rpdos(std::int64_t now_ns, FrameOutput& out) noexcept {
  for (int leg = 0; leg < kDriveCount; ++leg) {
    DriveCommander& d = drives_[static_cast<unsigned>(leg)];
    const DriveOutput o = d.update(pdo_.drive_status(leg), now_ns);
    if (o.send) (void)out.send(encode_drive_rpdo(d.node(), o.controlword, o.target_pu));
  }
}

void CanopenMaster::cycle(std::int64_t now_ns, FrameOutput& out) noexcept {
  if (state_ == MasterState::kIdle || state_ == MasterState::kShutDown) return;
  CountingOutput o(out, counters_);
  pdo_.end_cycle(now_ns, state_ == MasterState::kOperational);
  heartbeats_.check(now_ns);
  receiver_.cycle(now_ns);
  if (state_ == MasterState::kStartingUp || state_ == MasterState::kStartupFailed) {
    startup_.advance(now_ns, o);
    follow_startup();
  }
  if (state_ == MasterState::kOperational) {
    react_to_node_faults(now_ns);
    send_isolation_nmt(now_ns, o);
  }
  if (state_ == MasterState::kShuttingDown) {
    shutdown_.advance(now_ns, drives_, pdo_, o);
    if (shutdown_.done()) {
      state_ = MasterState::kShutDown;
      return;
    }
  }
  if (config_.cycle.rpdos_in_cycle &&
      (state_ == MasterState::kOperational || state_ == MasterState::kShuttingDown)) {
    send_rpdos(now_ns, o);
  }
  const bool running = state_ == MasterState::kStartingUp || state_ == MasterState::kOperational ||
                       state_ == MasterState::kShuttingDown;
  if (config_.cycle.produce_sync && running) (void)o.send(sync_.next());
}

void CanopenMaster::send_drive_rpdos(std::int64_t now_ns, FrameOutput& out) noexcept {
  if (state_ != MasterState::kOperational && state_ != MasterState::kShuttingDown) return;
  CountingOutput o(out, counters_);
  send_rpdos(now_ns, o);
}

bool CanopenMaster::enable_drives(std::int64_t now_ns) noexcept {
  if (state_ != MasterState::kOperational || isolated_ || nmt_start_due_ || network_fault())
    return false;
  for (DriveCommander& d : drives_) d.enable(now_ns);
  return true;
}

void CanopenMaster::disable_drives(std::int64_t now_ns) noexcept {
  for (DriveCommander& d : drives_) d.disable(now_ns);
}

void CanopenMaster::isolate_drives(std::int64_t now_ns) noexcept {
  for (DriveCommander& d : drives_) d.disable_at_once(now_ns);
  if (isolated_) return;
  isolated_ = true;
  nmt_stop_sent_ = false;
  nmt_start_due_ = false;
  isolated_ns_ = now_ns;
}

void CanopenMaster::rejoin_drives() noexcept {
  if (!isolated_) return;
  isolated_ = false;
  nmt_start_due_ = true;
}

void CanopenMaster::send_isolation_nmt(std::int64_t now_ns, FrameOutput& out) noexcept {
  if (isolated_ && !nmt_stop_sent_ && now_ns > isolated_ns_) {
    // A cycle after the disable voltage: a drive still enabled would take NMT stop as a lost
    // connection (0x6007) and fault.
    nmt_stop_sent_ = true;
    for (const DriveCommander& d : drives_) {
      (void)out.send(can::encode(can::NmtFrame{can::NmtCommand::kStop, d.node()}));
    }
  }
  if (nmt_start_due_) {
    nmt_start_due_ = false;
    for (const DriveCommander& d : drives_) {
      (void)out.send(can::encode(can::NmtFrame{can::NmtCommand::kStart, d.node()}));
    }
  }
}

void CanopenMaster::quick_stop_drives(std::int64_t now_ns) noexcept {
  for (DriveCommander& d : drives_) d.quick_stop(now_ns);
}

bool CanopenMaster::set_target_pu(int leg_index, std::int32_t target_pu,
                                  std::int64_t now_ns) noexcept {
  if (leg_index < 0 || leg_index >= kDriveCount) return false;
  if (state_ != MasterState::kOperational) return false;
  return drives_[static_cast<unsigned>(leg_index)].set_target_pu(target_pu, now_ns);
}

bool CanopenMaster::set_target_rad(int leg_index, double alpha_rad, std::int64_t now_ns) noexcept {
  return set_target_pu(leg_index, can::drive_rad_to_pu(config_.can.drive, alpha_rad), now_ns);
}

void CanopenMaster::shutdown(std::int64_t now_ns, NmtAfterShutdown after,
                             FrameOutput& out) noexcept {
  CountingOutput o(out, counters_);
  switch (state_) {
    case MasterState::kOperational:
      state_ = MasterState::kShuttingDown;
      shutdown_.begin(now_ns, after, drives_);
      return;
    case MasterState::kStartingUp:
    case MasterState::kStartupFailed:
      // This master has enabled no drive yet; the nodes are pre-operational or being started.
      startup_.cancel();
      if (after != NmtAfterShutdown::kNone) {
        const can::NmtCommand command = after == NmtAfterShutdown::kStopped
                                            ? can::NmtCommand::kStop
                                            : can::NmtCommand::kEnterPreOperational;
        for (int s = 0; s < kNodeCount; ++s) {
          (void)o.send(can::encode(can::NmtFrame{command, slots_[s].node_id}));
        }
      }
      state_ = MasterState::kShutDown;
      events_.push(EventKind::kShutdownComplete, 0, now_ns);
      return;
    case MasterState::kIdle:
      state_ = MasterState::kShutDown;
      return;
    case MasterState::kShuttingDown:
    case MasterState::kShutDown:
      return;
  }
}

bool CanopenMaster::all_drives_enabled() const noexcept {
  for (const DriveCommander& d : drives_) {
    if (!d.enabled()) return false;
  }
  return state_ == MasterState::kOperational;
}

double CanopenMaster::encoder_beta_rad(int leg_index) const noexcept {
  const auto i = static_cast<unsigned>(leg_index);
  return can::encoder_counts_to_rad(config_.can.encoders[i],
                                    pdo_.encoder(leg_index).position_counts);
}

double CanopenMaster::drive_alpha_rad(int leg_index) const noexcept {
  return can::drive_pu_to_rad(config_.can.drive, pdo_.drive_status(leg_index).position_actual_pu);
}

}  // namespace zenith::ctl::canopen
