// Network start-up: finds the six nodes, brings each to a known state, configures it over SDO and
// starts the network, failing with the node and step named.
//
// Per node, all six in parallel:
//   probe        SDO read of 0x1000 at once. Meanwhile a boot-up message means the node has just
//                (re)booted: it is in pre-operational with power-on values, go to configure.
//   probe answered (profile right): the node was already up, in an unknown NMT state with
//                unknown communication settings (e.g. the master restarted): NMT reset
//                communication, wait for its boot-up.
//   probe timed out: the node is stopped (no SDO), still booting, or absent: NMT reset
//                communication as well, and wait for its boot-up (boot_timeout_ns).
//   configure    the node's StepList (startup_plan.hpp); the last step starts its heartbeat, and
//                the consumer is armed then.
// When every node is configured: NMT start to each (encoders first), and every node must report
// operational in its heartbeat within operational_timeout_ns.
//
// A failure stops everything and leaves the network safe: NMT enter pre-operational to every
// node (no process data, so no drive gets a target) and an SDO write of controlword 0x0002
// (quick stop) to every drive, so one left running by a previous master stops on its own ramp.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "controller/canopen/config_step.hpp"
#include "controller/canopen/events.hpp"
#include "controller/canopen/frame_output.hpp"
#include "controller/canopen/heartbeat_monitor.hpp"
#include "controller/canopen/master_config.hpp"
#include "controller/canopen/node_configurator.hpp"
#include "controller/canopen/node_slots.hpp"

namespace zenith::ctl::canopen {

enum class StartupPhase : std::uint8_t { kIdle, kConfiguring, kStarting, kComplete, kFailed };

enum class NodeStartupPhase : std::uint8_t {
  kProbing,
  kWaitingBootUp,
  kConfiguring,
  kConfigured,
  kStarted,      ///< NMT start sent
  kOperational,  ///< heartbeat says operational
};

enum class StartupError : std::uint8_t {
  kNone,
  kStepFailed,      ///< an SDO step (the probe included) failed: StartupFailure::step
  kNoBootUp,        ///< no boot-up within boot_timeout_ns after NMT reset communication
  kUnstable,        ///< more boot-ups than max_boot_ups_per_node during start-up
  kNotOperational,  ///< no operational heartbeat within operational_timeout_ns of NMT start
  kHeartbeatLost,   ///< a configured node's heartbeat stopped during start-up
};

std::string_view to_string(StartupPhase phase) noexcept;
std::string_view to_string(NodeStartupPhase phase) noexcept;
std::string_view to_string(StartupError error) noexcept;

struct StartupFailure {
  StartupError error = StartupError::kNone;
  std::uint8_t node = 0;
  std::string_view node_label;
  NodeStartupPhase phase = NodeStartupPhase::kProbing;  ///< where the node was
  bool has_step = false;
  StepReport step;  ///< kStepFailed: the failing step, its SDO result and the value read
  std::int64_t t_ns = 0;
  std::array<char, 320> text{};
  std::size_t text_size = 0;
  /// One line naming node, step and reason, e.g. "start-up failed: ENC2 0x6001:00 encoder
  /// resolution (counts per revolution): read 4096, expected 65536".
  std::string_view message() const noexcept { return {text.data(), text_size}; }
};

class NetworkStartup {
 public:
  NetworkStartup(const NodeSlots& slots, const MasterConfig& config, HeartbeatMonitor& heartbeats,
                 EventLog& events) noexcept;

  /// Starts (again) from scratch: probes every node.
  void begin(std::int64_t now_ns, FrameOutput& out) noexcept;
  /// A boot-up message from the node in slot.
  void on_boot_up(int slot, std::int64_t t_ns, FrameOutput& out) noexcept;
  /// A frame on 0x580 + node of slot.
  void on_sdo_frame(int slot, const can::TimedFrame& frame, FrameOutput& out) noexcept;
  /// Timeouts, NMT start, the operational check; every cycle.
  void advance(std::int64_t now_ns, FrameOutput& out) noexcept;
  /// Abandons the start-up (shutdown before it completed); sends nothing.
  void cancel() noexcept;

  StartupPhase phase() const noexcept { return phase_; }
  const StartupFailure& failure() const noexcept { return failure_; }
  NodeStartupPhase node_phase(int slot) const noexcept {
    return nodes_[static_cast<unsigned>(slot)].phase;
  }
  int boot_ups(int slot) const noexcept { return nodes_[static_cast<unsigned>(slot)].boot_ups; }
  const NodeConfigurator& configurator(int slot) const noexcept {
    return configurators_[static_cast<unsigned>(slot)];
  }
  const StepList& plan(int slot) const noexcept { return plans_[static_cast<unsigned>(slot)]; }

 private:
  struct NodeProgress {
    NodeStartupPhase phase = NodeStartupPhase::kProbing;
    int boot_ups = 0;
    std::int64_t since_ns = 0;
  };

  void evaluate(int slot, std::int64_t t_ns, FrameOutput& out) noexcept;
  void configure(int slot, std::int64_t t_ns, FrameOutput& out) noexcept;
  void reset_communication(int slot, std::int64_t t_ns, FrameOutput& out) noexcept;
  void start_network(std::int64_t now_ns, FrameOutput& out) noexcept;
  void fail(StartupError error, int slot, std::int64_t t_ns, const StepReport* step,
            FrameOutput& out) noexcept;
  void enter_safe_state(std::int64_t t_ns, FrameOutput& out) noexcept;
  std::string_view describe(StartupError error, int slot, std::span<char> buf) const noexcept;

  const NodeSlots& slots_;
  StartupConfig config_;
  HeartbeatMonitor& heartbeats_;
  EventLog& events_;
  std::array<StepList, kNodeCount> plans_{};
  std::array<NodeConfigurator, kNodeCount> configurators_;
  std::array<NodeProgress, kNodeCount> nodes_{};
  StartupPhase phase_ = StartupPhase::kIdle;
  std::int64_t start_sent_ns_ = 0;
  StartupFailure failure_;
};

}  // namespace zenith::ctl::canopen
