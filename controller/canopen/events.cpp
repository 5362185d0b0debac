#include "controller/canopen/events.hpp"

#include <cinttypes>
#include <cstdio>

namespace zenith::ctl::canopen {

std::string_view to_string(EventKind kind) noexcept {
  switch (kind) {
    case EventKind::kBootUp:
      return "boot_up";
    case EventKind::kResetCommunication:
      return "reset_communication";
    case EventKind::kNodeConfigured:
      return "node_configured";
    case EventKind::kStartupComplete:
      return "startup_complete";
    case EventKind::kStartupFailed:
      return "startup_failed";
    case EventKind::kNodeRebooted:
      return "node_rebooted";
    case EventKind::kHeartbeatLost:
      return "heartbeat_lost";
    case EventKind::kHeartbeatResumed:
      return "heartbeat_resumed";
    case EventKind::kNmtStateUnexpected:
      return "nmt_state_unexpected";
    case EventKind::kEmcyError:
      return "emcy_error";
    case EventKind::kEmcyReset:
      return "emcy_reset";
    case EventKind::kPdoMissing:
      return "pdo_missing";
    case EventKind::kPdoResumed:
      return "pdo_resumed";
    case EventKind::kNodeFaultReaction:
      return "node_fault_reaction";
    case EventKind::kDriveEnabled:
      return "drive_enabled";
    case EventKind::kDriveDisabled:
      return "drive_disabled";
    case EventKind::kDriveLeftOperation:
      return "drive_left_operation";
    case EventKind::kDriveFault:
      return "drive_fault";
    case EventKind::kDriveSequenceTimeout:
      return "drive_sequence_timeout";
    case EventKind::kDriveFaultResetFailed:
      return "drive_fault_reset_failed";
    case EventKind::kDriveWarning:
      return "drive_warning";
    case EventKind::kDriveNotRemote:
      return "drive_not_remote";
    case EventKind::kTargetRejected:
      return "target_rejected";
    case EventKind::kShutdownComplete:
      return "shutdown_complete";
    case EventKind::kShutdownForced:
      return "shutdown_forced";
    case EventKind::kForeignRpdo:
      return "foreign_rpdo";
    case EventKind::kReceiverLost:
      return "receiver_lost";
    case EventKind::kReceiverResumed:
      return "receiver_resumed";
  }
  return "unknown";
}

void EventLog::push(const Event& event) noexcept {
  ++total_;
  if (size_ == kCapacity) {
    events_[head_] = event;  // overwrite the oldest
    head_ = (head_ + 1) % kCapacity;
    ++overwritten_;
    return;
  }
  events_[(head_ + size_) % kCapacity] = event;
  ++size_;
}

bool EventLog::pop(Event& out) noexcept {
  if (size_ == 0) return false;
  out = events_[head_];
  head_ = (head_ + 1) % kCapacity;
  --size_;
  return true;
}

std::string_view format_event(const Event& event, std::string_view label,
                              std::span<char> buf) noexcept {
  if (buf.empty()) return {};
  const std::int64_t s = event.t_ns / 1'000'000'000;
  const std::int64_t ns = event.t_ns % 1'000'000'000;
  const std::string_view kind = to_string(event.kind);
  const int n = std::snprintf(
      buf.data(), buf.size(),
      "%.*s %.*s code=0x%" PRIX32 " detail=%" PRId64 " at %" PRId64 ".%09" PRId64 " s",
      static_cast<int>(label.size()), label.data(), static_cast<int>(kind.size()), kind.data(),
      event.code, event.detail, s, ns < 0 ? -ns : ns);
  if (n < 0) return {};
  const auto len =
      static_cast<std::size_t>(n) < buf.size() ? static_cast<std::size_t>(n) : buf.size() - 1;
  return {buf.data(), len};
}

}  // namespace zenith::ctl::canopen
