#include "controller/canopen/shutdown_sequence.hpp"

#include "can_frames/frames/nmt.hpp"

namespace zenith::ctl::canopen {
namespace {

constexpr int kStandstillSamples = 2;

std::int64_t magnitude(std::int32_t v) noexcept {
  const auto w = static_cast<std::int64_t>(v);
  return w < 0 ? -w : w;
}

}  // namespace

std::string_view to_string(ShutdownPhase phase) noexcept {
  switch (phase) {
    case ShutdownPhase::kIdle:
      return "idle";
    case ShutdownPhase::kHolding:
      return "holding";
    case ShutdownPhase::kQuickStopping:
      return "quick_stopping";
    case ShutdownPhase::kDisabling:
      return "disabling";
    case ShutdownPhase::kDone:
      return "done";
  }
  return "unknown";
}

ShutdownSequence::ShutdownSequence(const ShutdownConfig& config, std::uint32_t silent_after_cycles,
                                   const NodeSlots& slots, EventLog& events) noexcept
    : config_(config),
      silent_after_cycles_(silent_after_cycles < 1 ? 1 : silent_after_cycles),
      slots_(slots),
      events_(events) {}

bool ShutdownSequence::silent(const PdoInput& inputs, int leg) const noexcept {
  const SampleClock& c = inputs.drive_status(leg).clock;
  return c.count == 0 || c.missing_cycles >= silent_after_cycles_;
}

void ShutdownSequence::begin(std::int64_t now_ns, NmtAfterShutdown after,
                             DriveCommanders& drives) noexcept {
  phase_ = ShutdownPhase::kHolding;
  after_ = after;
  since_ns_ = now_ns;
  still_cycles_ = {};
  velocity_count_ = {};
  forced_ = 0;
  for (DriveCommander& d : drives) d.freeze_targets(true);
}

void ShutdownSequence::disable_all(std::int64_t now_ns, DriveCommanders& drives) noexcept {
  for (DriveCommander& d : drives) d.disable(now_ns);
  phase_ = ShutdownPhase::kDisabling;
  since_ns_ = now_ns;
}

void ShutdownSequence::advance(std::int64_t now_ns, DriveCommanders& drives, const PdoInput& inputs,
                               FrameOutput& out) noexcept {
  switch (phase_) {
    case ShutdownPhase::kIdle:
    case ShutdownPhase::kDone:
      return;
    case ShutdownPhase::kHolding: {
      bool all_still = true;
      bool any_silent = false;
      for (int leg = 0; leg < kDriveCount; ++leg) {
        const auto i = static_cast<unsigned>(leg);
        if (!drives[i].enabled()) continue;
        any_silent = any_silent || silent(inputs, leg);
        const DriveVelocitySample& v = inputs.drive_velocity(leg);
        if (v.clock.count != velocity_count_[i]) {
          velocity_count_[i] = v.clock.count;
          const bool still = magnitude(v.velocity_actual_pu_s) <= config_.standstill_velocity_pu_s;
          still_cycles_[i] = still ? still_cycles_[i] + 1 : 0;
        }
        if (still_cycles_[i] < kStandstillSamples) all_still = false;
      }
      if (all_still) {
        disable_all(now_ns, drives);
      } else if (any_silent || now_ns - since_ns_ > config_.standstill_timeout_ns) {
        for (DriveCommander& d : drives) d.quick_stop(now_ns);  // the drive's own ramp
        phase_ = ShutdownPhase::kQuickStopping;
        since_ns_ = now_ns;
      }
      return;
    }
    case ShutdownPhase::kQuickStopping: {
      bool any_enabled = false;
      for (int leg = 0; leg < kDriveCount; ++leg) {
        const DriveCommander& d = drives[static_cast<unsigned>(leg)];
        any_enabled =
            any_enabled || (d.state() == DriveState::kOperationEnabled && !silent(inputs, leg));
      }
      if (!any_enabled || now_ns - since_ns_ > config_.standstill_timeout_ns) {
        disable_all(now_ns, drives);
      }
      return;
    }
    case ShutdownPhase::kDisabling: {
      bool all_off = true;
      for (const DriveCommander& d : drives) all_off = all_off && d.power_off();
      if (all_off || now_ns - since_ns_ > config_.disable_timeout_ns) finish(now_ns, drives, out);
      return;
    }
  }
}

void ShutdownSequence::finish(std::int64_t now_ns, DriveCommanders& drives,
                              FrameOutput& out) noexcept {
  forced_ = 0;
  std::array<bool, kNodeCount> stopped{};
  for (int leg = 0; leg < kDriveCount; ++leg) {
    const DriveCommander& d = drives[static_cast<unsigned>(leg)];
    if (d.power_off()) continue;
    ++forced_;
    stopped[static_cast<unsigned>(drive_slot(leg))] = true;
    events_.push(EventKind::kShutdownForced, d.node(), now_ns, d.controlword(),
                 static_cast<std::int64_t>(d.state()));
    (void)out.send(can::encode(can::NmtFrame{can::NmtCommand::kStop, d.node()}));
  }
  if (after_ != NmtAfterShutdown::kNone) {
    const can::NmtCommand command = after_ == NmtAfterShutdown::kStopped
                                        ? can::NmtCommand::kStop
                                        : can::NmtCommand::kEnterPreOperational;
    for (int s = 0; s < kNodeCount; ++s) {
      if (stopped[static_cast<unsigned>(s)]) continue;  // stays stopped
      (void)out.send(can::encode(can::NmtFrame{command, slots_[s].node_id}));
    }
  }
  phase_ = ShutdownPhase::kDone;
  events_.push(EventKind::kShutdownComplete, 0, now_ns, static_cast<std::uint32_t>(forced_));
}

}  // namespace zenith::ctl::canopen
