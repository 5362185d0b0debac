// What happened on the network, as plain records in a fixed ring: the caller drains them each
// cycle into telemetry and logs. Pushing never allocates; when the ring is full the oldest
// record is overwritten and counted, so the newest (most relevant) ones survive.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace zenith::ctl::canopen {

enum class EventKind : std::uint8_t {
  // start-up
  kBootUp,              ///< boot-up message during start-up
  kResetCommunication,  ///< NMT reset communication sent to a node found already up
  kNodeConfigured,      ///< all SDO steps of a node done
  kStartupComplete,     ///< every node operational (heartbeat confirmed)
  kStartupFailed,       ///< see CanopenMaster::startup_failure(); node is the failing node
  // node monitoring
  kNodeRebooted,        ///< boot-up after start-up: the node lost its configuration
  kHeartbeatLost,       ///< code: consumer timeout in ms
  kHeartbeatResumed,    ///< code: NMT state now
  kNmtStateUnexpected,  ///< code: NMT state reported, detail: the state expected
  kEmcyError,           ///< code: error code, detail: error register
  kEmcyReset,           ///< error reset (0x0000) received
  kPdoMissing,          ///< code: cycles without a sample (the limit)
  kPdoResumed,          ///< code: cycles it was missing
  kNodeFaultReaction,   ///< drives quick-stopped because of a node fault (node: the cause)
  // drives (code: statusword, detail: DriveState)
  kDriveEnabled,           ///< operation enabled, targets accepted; detail: position pu
  kDriveDisabled,          ///< switch on disabled reached by a disable or shutdown
  kDriveLeftOperation,     ///< left operation enabled without being asked
  kDriveFault,             ///< fault or fault reaction active seen
  kDriveSequenceTimeout,   ///< a state did not come within the timeout
  kDriveFaultResetFailed,  ///< still in fault after the reset attempts
  kDriveWarning,           ///< statusword bit 7 rose
  kDriveNotRemote,         ///< statusword bit 9 clear: the drive ignores the controlword
  kTargetRejected,         ///< a target step above DriveCommanderConfig::max_target_step_pu
  // shutdown
  kShutdownComplete,
  kShutdownForced,  ///< a drive did not confirm switch on disabled in time
  // other masters
  kForeignRpdo,  ///< a frame on a drive's RPDO COB-ID not sent by this master; code: COB-ID
  // tracking receiver (receiver_link.hpp): events, never a node fault
  kReceiverLost,     ///< no TPDO for the timeout; code: timeout in ms
  kReceiverResumed,  ///< TPDOs again after a loss
};

std::string_view to_string(EventKind kind) noexcept;

struct Event {
  EventKind kind = EventKind::kBootUp;
  std::uint8_t node = 0;  ///< node id, 0 for network-wide events
  std::int64_t t_ns = 0;
  std::uint32_t code = 0;   ///< see EventKind
  std::int64_t detail = 0;  ///< see EventKind
};

class EventLog {
 public:
  static constexpr std::size_t kCapacity = 128;

  void push(const Event& event) noexcept;
  void push(EventKind kind, std::uint8_t node, std::int64_t t_ns, std::uint32_t code = 0,
            std::int64_t detail = 0) noexcept {
    push(Event{kind, node, t_ns, code, detail});
  }
  /// The oldest record, removed; false when empty.
  bool pop(Event& out) noexcept;
  std::size_t size() const noexcept { return size_; }
  bool empty() const noexcept { return size_ == 0; }
  /// i-th oldest record still held.
  const Event& operator[](std::size_t i) const noexcept { return events_[(head_ + i) % kCapacity]; }
  void clear() noexcept { head_ = size_ = 0; }
  std::uint64_t overwritten() const noexcept { return overwritten_; }
  std::uint64_t total() const noexcept { return total_; }

 private:
  std::array<Event, kCapacity> events_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  std::uint64_t overwritten_ = 0;
  std::uint64_t total_ = 0;
};

/// "ENC2 heartbeat_lost code=300 detail=0 at 1.230000000 s" into buf (NUL-terminated, cut to
/// fit); returns the text. label is the node's name (NodeSlots::label_of).
std::string_view format_event(const Event& event, std::string_view label,
                              std::span<char> buf) noexcept;

}  // namespace zenith::ctl::canopen
