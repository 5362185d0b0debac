#include "controller/canopen/heartbeat_monitor.hpp"

namespace zenith::ctl::canopen {

HeartbeatMonitor::HeartbeatMonitor(const NodeSlots& slots, EventLog& events) noexcept
    : slots_(slots), events_(events) {}

void HeartbeatMonitor::reset() noexcept { status_ = {}; }

void HeartbeatMonitor::arm(int slot, std::int64_t timeout_ns, std::int64_t now_ns) noexcept {
  HeartbeatStatus& s = status_[static_cast<unsigned>(slot)];
  s.monitored = true;
  s.lost = false;
  s.timeout_ns = timeout_ns;
  s.last_ns = now_ns;
}

void HeartbeatMonitor::disarm(int slot) noexcept {
  HeartbeatStatus& s = status_[static_cast<unsigned>(slot)];
  s.monitored = false;
  s.lost = false;
}

bool HeartbeatMonitor::on_heartbeat(int slot, can::NmtState state, std::int64_t t_ns) noexcept {
  HeartbeatStatus& s = status_[static_cast<unsigned>(slot)];
  const bool boot_up = state == can::NmtState::kBootUp;
  s.seen = true;
  ++s.heartbeats;
  if (boot_up) ++s.boot_ups;
  // After a boot-up the node is pre-operational (CiA 301); keep the state a node can be in.
  s.state = boot_up ? can::NmtState::kPreOperational : state;
  if (t_ns > s.last_ns) s.last_ns = t_ns;  // a late-stamped frame must not move time back
  if (s.lost) {
    s.lost = false;
    events_.push(EventKind::kHeartbeatResumed, slots_[slot].node_id, t_ns,
                 static_cast<std::uint32_t>(s.state));
  }
  return boot_up;
}

void HeartbeatMonitor::check(std::int64_t now_ns) noexcept {
  for (int slot = 0; slot < kNodeCount; ++slot) {
    HeartbeatStatus& s = status_[static_cast<unsigned>(slot)];
    if (!s.monitored || s.lost || now_ns - s.last_ns <= s.timeout_ns) continue;
    s.lost = true;
    events_.push(EventKind::kHeartbeatLost, slots_[slot].node_id, now_ns,
                 static_cast<std::uint32_t>(s.timeout_ns / 1'000'000), s.last_ns);
  }
}

}  // namespace zenith::ctl::canopen
