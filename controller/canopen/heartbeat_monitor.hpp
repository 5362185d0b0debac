// Heartbeat consumer (CiA 301) for the master's nodes: each node is armed with a consumer timeout
// once its producer time (0x1017) is configured, and is lost when no heartbeat arrives within
// it. Boot-up messages (heartbeat state 0) are counted and reported to the caller, which knows
// whether one is expected (start-up) or means the node rebooted (mid-run).
#pragma once

#include <array>
#include <cstdint>

#include "can_frames/frames/canopen_values.hpp"
#include "controller/canopen/events.hpp"
#include "controller/canopen/node_slots.hpp"

namespace zenith::ctl::canopen {

struct HeartbeatStatus {
  bool monitored = false;  ///< armed: a consumer timeout applies
  bool lost = false;       ///< monitored and silent for longer than timeout_ns
  bool seen = false;       ///< a heartbeat (or boot-up) arrived since reset
  can::NmtState state = can::NmtState::kBootUp;  ///< last reported; pre-operational after a boot-up
  std::int64_t last_ns = 0;     ///< last heartbeat, or the arming instant before the first one
  std::int64_t timeout_ns = 0;  ///< consumer timeout
  std::uint64_t heartbeats = 0;
  std::uint32_t boot_ups = 0;
};

class HeartbeatMonitor {
 public:
  HeartbeatMonitor(const NodeSlots& slots, EventLog& events) noexcept;

  /// Forgets everything (a new start-up).
  void reset() noexcept;
  /// Expects a heartbeat within timeout_ns from now_ns, then within timeout_ns of each other.
  void arm(int slot, std::int64_t timeout_ns, std::int64_t now_ns) noexcept;
  void disarm(int slot) noexcept;
  /// A decoded heartbeat. Returns true for a boot-up message. A lost node that is heard again
  /// gives kHeartbeatResumed.
  bool on_heartbeat(int slot, can::NmtState state, std::int64_t t_ns) noexcept;
  /// Declares lost nodes (kHeartbeatLost, once per loss).
  void check(std::int64_t now_ns) noexcept;

  const HeartbeatStatus& status(int slot) const noexcept {
    return status_[static_cast<unsigned>(slot)];
  }

 private:
  const NodeSlots& slots_;
  EventLog& events_;
  std::array<HeartbeatStatus, kNodeCount> status_{};
};

}  // namespace zenith::ctl::canopen
