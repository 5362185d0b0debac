#include "controller/canopen/receiver_link.hpp"

#include "can_frames/frames/canopen_ids.hpp"
#include "can_frames/frames/nmt.hpp"
#include "can_frames/frames/pdo.hpp"

namespace zenith::ctl::canopen {

ReceiverLink::ReceiverLink(const ReceiverLinkConfig& config, std::uint8_t node_id,
                           EventLog& events) noexcept
    : config_(config), node_id_(node_id), events_(events) {}

void ReceiverLink::start(std::int64_t now_ns, FrameOutput& out) noexcept {
  if (!config_.expected) return;
  sample_ = {};
  alive_ = false;
  lost_reported_ = false;
  started_ = true;
  watch_from_ns_ = now_ns;
  (void)out.send(can::encode(can::NmtFrame{can::NmtCommand::kResetCommunication, node_id_}));
  events_.push(EventKind::kResetCommunication, node_id_, now_ns);
}

bool ReceiverLink::on_frame(const can::TimedFrame& timed, FrameOutput& out) noexcept {
  if (!config_.expected) return false;
  const std::uint32_t id = timed.frame.id;
  const std::uint32_t node = node_id_;
  if (id == can::kIdTpdo1Base + node) {
    on_tpdo(timed);
    return true;
  }
  if (id == can::kIdHeartbeatBase + node) {
    on_heartbeat(timed, out);
    return true;
  }
  return false;
}

void ReceiverLink::on_tpdo(const can::TimedFrame& timed) noexcept {
  can::ReceiverLevel level;
  if (!can::decode(timed.frame, level).ok()) {
    ++counters_.bad_frames;
    return;
  }
  ++counters_.tpdos;
  sample_.received_ns = timed.t_ns;
  sample_.level_dbm = 0.01 * level.level_centi_dbm;
  sample_.cn0_dbhz = 0.01 * level.cn0_centi_dbhz;
  sample_.locked = level.locked;
  sample_.level_valid = level.level_valid;
  sample_.interference = level.interference;
  sample_.counter = level.counter;
  ++sample_.count;
  watch_from_ns_ = timed.t_ns;
  if (lost_reported_) events_.push(EventKind::kReceiverResumed, node_id_, timed.t_ns);
  lost_reported_ = false;
  alive_ = true;
}

void ReceiverLink::on_heartbeat(const can::TimedFrame& timed, FrameOutput& out) noexcept {
  can::Heartbeat hb;
  if (!can::decode(timed.frame, hb).ok()) {
    ++counters_.bad_frames;
    return;
  }
  if (!started_) return;
  if (hb.state == can::NmtState::kBootUp) {
    ++counters_.boot_ups;
    events_.push(EventKind::kBootUp, node_id_, timed.t_ns);
  }
  if (hb.state == can::NmtState::kBootUp || hb.state == can::NmtState::kPreOperational) {
    (void)out.send(can::encode(can::NmtFrame{can::NmtCommand::kStart, node_id_}));
  }
}

void ReceiverLink::cycle(std::int64_t now_ns) noexcept {
  if (!started_ || lost_reported_) return;
  if (now_ns - watch_from_ns_ <= config_.lost_timeout_ns) return;
  alive_ = false;
  lost_reported_ = true;
  ++counters_.losses;
  events_.push(EventKind::kReceiverLost, node_id_, now_ns,
               static_cast<std::uint32_t>(config_.lost_timeout_ns / 1'000'000));
}

}  // namespace zenith::ctl::canopen
