// Runs a node's configuration steps (StepList) one after the other through its SDO channel:
// the next step starts as soon as the previous one is answered (from on_sdo_frame), so a node is
// configured at bus speed rather than one step per cycle. The first failing step stops the run
// and stays in last_report().
#pragma once

#include <cstdint>

#include "controller/canopen/config_step.hpp"
#include "controller/canopen/frame_output.hpp"
#include "controller/canopen/node_slots.hpp"
#include "controller/canopen/sdo_client.hpp"

namespace zenith::ctl::canopen {

enum class ConfiguratorState : std::uint8_t { kIdle, kRunning, kDone, kFailed };

class NodeConfigurator {
 public:
  NodeConfigurator(const NodeSlot& slot, SdoTiming timing) noexcept;

  /// Copies the steps (drops a run in progress).
  void load(const StepList& steps) noexcept;
  /// Runs steps first .. end - 1 (end < 0: to the last) from now.
  void run(int first, int end, std::int64_t now_ns, FrameOutput& out) noexcept;
  /// A frame on 0x580 + node.
  void on_sdo_frame(const can::TimedFrame& frame, FrameOutput& out) noexcept;
  /// SDO timeouts, re-reads.
  void advance(std::int64_t now_ns, FrameOutput& out) noexcept;
  /// Stops the run (an answer still on its way counts as stray).
  void cancel() noexcept;

  ConfiguratorState state() const noexcept { return state_; }
  bool running() const noexcept { return state_ == ConfiguratorState::kRunning; }
  /// The step that ended last: the failing one after kFailed, the last one after kDone.
  const StepReport& last_report() const noexcept { return report_; }
  int steps_done() const noexcept { return done_; }
  const StepList& steps() const noexcept { return steps_; }
  const SdoClientChannel& sdo() const noexcept { return sdo_; }

 private:
  void start_step(std::int64_t now_ns, FrameOutput& out) noexcept;
  void conclude(const SdoResult& result, FrameOutput& out) noexcept;

  NodeSlot slot_;
  SdoClientChannel sdo_;
  StepList steps_;
  ConfiguratorState state_ = ConfiguratorState::kIdle;
  int next_ = 0;
  int end_ = 0;
  int done_ = 0;
  std::uint8_t reads_ = 0;  ///< reads of the current kExpect step
  bool waiting_reread_ = false;
  std::int64_t reread_at_ns_ = 0;
  StepReport report_;
};

}  // namespace zenith::ctl::canopen
