#include "controller/canopen/network_startup.hpp"

#include <cinttypes>
#include <cstdio>

#include "can_frames/frames/nmt.hpp"
#include "controller/canopen/cia402.hpp"
#include "controller/canopen/startup_plan.hpp"

namespace zenith::ctl::canopen {
namespace {

std::array<NodeConfigurator, kNodeCount> make_configurators(const NodeSlots& slots,
                                                            SdoTiming timing) noexcept {
  return {NodeConfigurator(slots[0], timing), NodeConfigurator(slots[1], timing),
          NodeConfigurator(slots[2], timing), NodeConfigurator(slots[3], timing),
          NodeConfigurator(slots[4], timing), NodeConfigurator(slots[5], timing)};
}

void send_nmt(can::NmtCommand command, std::uint8_t node, FrameOutput& out) noexcept {
  (void)out.send(can::encode(can::NmtFrame{command, node}));
}

/// The length snprintf wrote into a buffer of `capacity` (it may have cut the text).
std::size_t printed(int k, std::size_t capacity) noexcept {
  if (k < 0 || capacity == 0) return 0;
  const auto n = static_cast<std::size_t>(k);
  return n < capacity ? n : capacity - 1;
}

StepList safe_state_steps() noexcept {
  StepList s;
  s.push(ConfigStep::write("controlword: quick stop (safe state)", 0x6040, 0, ValueType::kU16,
                           kCwQuickStop));
  return s;
}

}  // namespace

std::string_view to_string(StartupPhase phase) noexcept {
  switch (phase) {
    case StartupPhase::kIdle:
      return "idle";
    case StartupPhase::kConfiguring:
      return "configuring";
    case StartupPhase::kStarting:
      return "starting";
    case StartupPhase::kComplete:
      return "complete";
    case StartupPhase::kFailed:
      return "failed";
  }
  return "unknown";
}

std::string_view to_string(NodeStartupPhase phase) noexcept {
  switch (phase) {
    case NodeStartupPhase::kProbing:
      return "probing";
    case NodeStartupPhase::kWaitingBootUp:
      return "waiting_boot_up";
    case NodeStartupPhase::kConfiguring:
      return "configuring";
    case NodeStartupPhase::kConfigured:
      return "configured";
    case NodeStartupPhase::kStarted:
      return "started";
    case NodeStartupPhase::kOperational:
      return "operational";
  }
  return "unknown";
}

std::string_view to_string(StartupError error) noexcept {
  switch (error) {
    case StartupError::kNone:
      return "none";
    case StartupError::kStepFailed:
      return "step_failed";
    case StartupError::kNoBootUp:
      return "no_boot_up";
    case StartupError::kUnstable:
      return "unstable";
    case StartupError::kNotOperational:
      return "not_operational";
    case StartupError::kHeartbeatLost:
      return "heartbeat_lost";
  }
  return "unknown";
}

NetworkStartup::NetworkStartup(const NodeSlots& slots, const MasterConfig& config,
                               HeartbeatMonitor& heartbeats, EventLog& events) noexcept
    : slots_(slots),
      config_(config.startup),
      heartbeats_(heartbeats),
      events_(events),
      configurators_(make_configurators(slots, config.startup.sdo)) {
  for (int s = 0; s < kNodeCount; ++s) {
    const NodeSlot& n = slots[s];
    plans_[static_cast<unsigned>(s)] =
        n.kind == NodeKind::kDrive
            ? drive_steps(config_, n.node_id)
            : encoder_steps(config_, n.node_id,
                            config.can.encoders[static_cast<unsigned>(n.leg_index)].counts_per_rev);
  }
}

void NetworkStartup::begin(std::int64_t now_ns, FrameOutput& out) noexcept {
  phase_ = StartupPhase::kConfiguring;
  failure_ = StartupFailure{};
  for (int s = 0; s < kNodeCount; ++s) {
    const auto i = static_cast<unsigned>(s);
    nodes_[i] = NodeProgress{NodeStartupPhase::kProbing, 0, now_ns};
    configurators_[i].load(plans_[i]);
    configurators_[i].run(0, 1, now_ns, out);  // step 0, the device type, is the probe
  }
}

void NetworkStartup::cancel() noexcept {
  for (NodeConfigurator& c : configurators_) c.cancel();
  phase_ = StartupPhase::kIdle;
}

void NetworkStartup::configure(int slot, std::int64_t t_ns, FrameOutput& out) noexcept {
  const auto i = static_cast<unsigned>(slot);
  heartbeats_.disarm(slot);
  nodes_[i].phase = NodeStartupPhase::kConfiguring;
  nodes_[i].since_ns = t_ns;
  configurators_[i].load(plans_[i]);
  configurators_[i].run(0, -1, t_ns, out);
}

void NetworkStartup::reset_communication(int slot, std::int64_t t_ns, FrameOutput& out) noexcept {
  const auto i = static_cast<unsigned>(slot);
  send_nmt(can::NmtCommand::kResetCommunication, slots_[slot].node_id, out);
  events_.push(EventKind::kResetCommunication, slots_[slot].node_id, t_ns);
  nodes_[i].phase = NodeStartupPhase::kWaitingBootUp;
  nodes_[i].since_ns = t_ns;
}

void NetworkStartup::on_boot_up(int slot, std::int64_t t_ns, FrameOutput& out) noexcept {
  if (phase_ != StartupPhase::kConfiguring && phase_ != StartupPhase::kStarting) return;
  NodeProgress& p = nodes_[static_cast<unsigned>(slot)];
  ++p.boot_ups;
  events_.push(EventKind::kBootUp, slots_[slot].node_id, t_ns,
               static_cast<std::uint32_t>(p.boot_ups));
  if (p.boot_ups > config_.max_boot_ups_per_node) {
    fail(StartupError::kUnstable, slot, t_ns, nullptr, out);
    return;
  }
  // Whatever the node was doing, it is now pre-operational with power-on values: configure it
  // (again). A node that reboots after NMT start is started again with the others.
  if (phase_ == StartupPhase::kStarting) phase_ = StartupPhase::kConfiguring;
  configure(slot, t_ns, out);
}

void NetworkStartup::on_sdo_frame(int slot, const can::TimedFrame& frame,
                                  FrameOutput& out) noexcept {
  configurators_[static_cast<unsigned>(slot)].on_sdo_frame(frame, out);
  if (phase_ == StartupPhase::kConfiguring || phase_ == StartupPhase::kStarting) {
    evaluate(slot, frame.t_ns, out);
  }
}

void NetworkStartup::evaluate(int slot, std::int64_t t_ns, FrameOutput& out) noexcept {
  const auto i = static_cast<unsigned>(slot);
  NodeProgress& p = nodes_[i];
  const NodeConfigurator& c = configurators_[i];
  if (p.phase == NodeStartupPhase::kProbing) {
    if (c.state() == ConfiguratorState::kDone) {
      reset_communication(slot, t_ns, out);  // up already, in a state we do not know
    } else if (c.state() == ConfiguratorState::kFailed) {
      const StepReport& r = c.last_report();
      if (r.outcome == StepOutcome::kSdoFailed && r.sdo.outcome == SdoOutcome::kTimeout) {
        reset_communication(slot, t_ns, out);  // stopped, booting or absent
      } else {
        fail(StartupError::kStepFailed, slot, t_ns, &r, out);  // a wrong device answers
      }
    }
    return;
  }
  if (p.phase != NodeStartupPhase::kConfiguring) return;
  if (c.state() == ConfiguratorState::kDone) {
    p.phase = NodeStartupPhase::kConfigured;
    p.since_ns = t_ns;
    heartbeats_.arm(slot, config_.heartbeat_timeout_ns(), t_ns);
    events_.push(EventKind::kNodeConfigured, slots_[slot].node_id, t_ns,
                 static_cast<std::uint32_t>(c.steps_done()));
  } else if (c.state() == ConfiguratorState::kFailed) {
    fail(StartupError::kStepFailed, slot, t_ns, &c.last_report(), out);
  }
}

void NetworkStartup::start_network(std::int64_t now_ns, FrameOutput& out) noexcept {
  // Encoders first, so that feedback flows before the drives' first status.
  for (int s = kNodeCount - 1; s >= 0; --s) {
    NodeProgress& p = nodes_[static_cast<unsigned>(s)];
    if (p.phase == NodeStartupPhase::kOperational) continue;
    send_nmt(can::NmtCommand::kStart, slots_[s].node_id, out);
    p.phase = NodeStartupPhase::kStarted;
    p.since_ns = now_ns;
  }
  phase_ = StartupPhase::kStarting;
  start_sent_ns_ = now_ns;
}

void NetworkStartup::advance(std::int64_t now_ns, FrameOutput& out) noexcept {
  if (phase_ == StartupPhase::kFailed) {
    for (NodeConfigurator& c : configurators_) c.advance(now_ns, out);  // safe-state writes
    return;
  }
  if (phase_ != StartupPhase::kConfiguring && phase_ != StartupPhase::kStarting) return;
  bool all_configured = true;
  for (int s = 0; s < kNodeCount; ++s) {
    const auto i = static_cast<unsigned>(s);
    configurators_[i].advance(now_ns, out);
    evaluate(s, now_ns, out);
    if (phase_ == StartupPhase::kFailed) return;
    const NodeProgress& p = nodes_[i];
    if (p.phase == NodeStartupPhase::kWaitingBootUp &&
        now_ns - p.since_ns > config_.boot_timeout_ns) {
      fail(StartupError::kNoBootUp, s, now_ns, nullptr, out);
      return;
    }
    if (p.phase >= NodeStartupPhase::kConfigured && heartbeats_.status(s).lost) {
      fail(StartupError::kHeartbeatLost, s, now_ns, nullptr, out);
      return;
    }
    if (p.phase < NodeStartupPhase::kConfigured) all_configured = false;
  }
  if (phase_ == StartupPhase::kConfiguring) {
    if (all_configured) start_network(now_ns, out);
    return;
  }
  bool all_operational = true;
  for (int s = 0; s < kNodeCount; ++s) {
    NodeProgress& p = nodes_[static_cast<unsigned>(s)];
    const HeartbeatStatus& h = heartbeats_.status(s);
    if (p.phase == NodeStartupPhase::kStarted && h.state == can::NmtState::kOperational &&
        h.last_ns >= p.since_ns) {
      p.phase = NodeStartupPhase::kOperational;
    }
    if (p.phase != NodeStartupPhase::kOperational) {
      all_operational = false;
      if (now_ns - p.since_ns > config_.operational_timeout_ns) {
        fail(StartupError::kNotOperational, s, now_ns, nullptr, out);
        return;
      }
    }
  }
  if (all_operational) {
    phase_ = StartupPhase::kComplete;
    events_.push(EventKind::kStartupComplete, 0, now_ns);
  }
}

std::string_view NetworkStartup::describe(StartupError error, int slot,
                                          std::span<char> buf) const noexcept {
  const NodeSlot& n = slots_[slot];
  const int w = static_cast<int>(n.label.size());
  const unsigned id = n.node_id;
  int k = 0;
  switch (error) {
    case StartupError::kNoBootUp:
      k = std::snprintf(buf.data(), buf.size(),
                        "%.*s (node 0x%02X): no boot-up within %" PRId64
                        " ms after NMT reset communication (node absent or not powered?)",
                        w, n.label.data(), id, config_.boot_timeout_ns / kNsPerMs);
      break;
    case StartupError::kUnstable:
      k = std::snprintf(buf.data(), buf.size(),
                        "%.*s (node 0x%02X): %d boot-ups during start-up (node keeps rebooting)", w,
                        n.label.data(), id, nodes_[static_cast<unsigned>(slot)].boot_ups);
      break;
    case StartupError::kNotOperational:
      k = std::snprintf(buf.data(), buf.size(),
                        "%.*s (node 0x%02X): no operational heartbeat within %" PRId64
                        " ms of NMT start (heartbeat state 0x%02X)",
                        w, n.label.data(), id, config_.operational_timeout_ns / kNsPerMs,
                        static_cast<unsigned>(heartbeats_.status(slot).state));
      break;
    default:
      k = std::snprintf(buf.data(), buf.size(),
                        "%.*s (node 0x%02X): heartbeat lost (no heartbeat for %" PRId64 " ms)", w,
                        n.label.data(), id, config_.heartbeat_timeout_ns() / kNsPerMs);
      break;
  }
  return {buf.data(), printed(k, buf.size())};
}

void NetworkStartup::fail(StartupError error, int slot, std::int64_t t_ns, const StepReport* step,
                          FrameOutput& out) noexcept {
  const NodeSlot& n = slots_[slot];
  failure_ = StartupFailure{};
  failure_.error = error;
  failure_.node = n.node_id;
  failure_.node_label = n.label;
  failure_.phase = nodes_[static_cast<unsigned>(slot)].phase;
  failure_.t_ns = t_ns;
  std::array<char, 256> detail{};
  std::string_view what;
  if (step != nullptr) {
    failure_.has_step = true;
    failure_.step = *step;
    what = format_step_report(*step, detail);
  } else {
    what = describe(error, slot, detail);
  }
  const int k = std::snprintf(failure_.text.data(), failure_.text.size(), "start-up failed: %.*s",
                              static_cast<int>(what.size()), what.data());
  failure_.text_size = printed(k, failure_.text.size());
  phase_ = StartupPhase::kFailed;
  events_.push(EventKind::kStartupFailed, n.node_id, t_ns, static_cast<std::uint32_t>(error));
  enter_safe_state(t_ns, out);
}

void NetworkStartup::enter_safe_state(std::int64_t t_ns, FrameOutput& out) noexcept {
  for (int s = 0; s < kNodeCount; ++s) {
    configurators_[static_cast<unsigned>(s)].cancel();
    send_nmt(can::NmtCommand::kEnterPreOperational, slots_[s].node_id, out);
  }
  const StepList safe = safe_state_steps();
  for (int leg = 0; leg < kDriveCount; ++leg) {
    NodeConfigurator& c = configurators_[static_cast<unsigned>(drive_slot(leg))];
    c.load(safe);
    c.run(0, -1, t_ns, out);
  }
}

}  // namespace zenith::ctl::canopen
