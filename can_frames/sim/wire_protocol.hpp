// The built-in bus's wire protocol between zenith-canbus and its clients: fixed-layout
// messages. A client connects over a Unix SOCK_SEQPACKET socket (HELLO, then a WELCOME that
// carries the shared memory, shm_channel.hpp); a participant or observer then exchanges every
// message through its channel's rings, and the socket only tells the daemon that it is alive.
// Control connections keep to the socket.
//
// In virtual time the rings are not used: the WELCOME hands over the shared timeline
// (shared_timeline.hpp), where the participants send, block and advance time themselves; SEND,
// BLOCK and the rest stay for real time. Control messages still work on the socket.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "can_frames/bus/bus.hpp"
#include "can_frames/bus/can_frame.hpp"

namespace zenith::can::sim {

/// 3: FaultRule gained probability_ppm and seed. 4: virtual time in the shared timeline.
inline constexpr std::uint32_t kProtocolVersion = 6;

enum class MsgType : std::uint8_t {
  // client → daemon
  kHello = 1,     ///< name, flags (HelloFlags), filters; version in arg
  kSend,          ///< frame to transmit; t_ns = when it was sent (real time, CLOCK_MONOTONIC)
  kFilters,       ///< replace receive filters (n, filters)
  kBlock,         ///< virtual time: block until t_ns; arg = 1 to wake on a matching frame
  kWakeFilters,   ///< virtual time: only frames matching these wake a blocked receive
  kStart,         ///< control: start virtual time once arg participants have joined
  kFaultAdd,      ///< control: add a fault rule (fault)
  kFaultClear,    ///< control: remove every fault rule
  kStatsRequest,  ///< control: ask for statistics (answered by kStats messages, then kStatsEnd)
  kShutdown,      ///< control: end the daemon
  kBye,           ///< leaving: the frames before it still go out
  kAbort,         ///< real time: withdraw the frames queued and not started (sent back aborted)
  // daemon → client
  kWelcome = 64,  ///< t_ns = now; flags: 1 when time has started; carries the bell page's
                  ///< fd, then in real time (not for control) the channel's fd. Virtual time:
                  ///< arg bit 0 set, bits 32-63 the connection number; the second fd is the
                  ///< shared timeline (shared_timeline.hpp) and `reserved` the client's slot
  kFrame,         ///< a delivered frame, t_ns = end of transmission; flags: FrameFlags
  kWake,          ///< virtual time: the block ended at t_ns without a frame
  kStats,         ///< one statistics record (stats)
  kStatsEnd,
  kError,  ///< text in name; the daemon closes the connection after it
};

enum HelloFlags : std::uint8_t {
  kHelloReceiveOwn = 0x1,
  kHelloReceiveErrors = 0x2,
  kHelloObserver = 0x4,  ///< receives everything, never sends, never holds back virtual time
  kHelloControl = 0x8,   ///< control connection: no frames, not a participant
};

enum FrameFlags : std::uint8_t {
  kFrameOwn = 0x2,      ///< delivered to its sender (kHelloReceiveOwn)
  kFrameAborted = 0x4,  ///< with kFrameOwn: withdrawn by kAbort, never on the bus
};

/// What a fault rule does to the frames it matches.
enum class FaultAction : std::uint8_t {
  kDrop = 1,    ///< never delivered (the sender still sees it sent)
  kDelay,       ///< delivered `value` ns later (re-arbitrated then)
  kCorrupt,     ///< data byte `byte_index` XOR `value` (receivers see a wrong payload)
  kErrorFrame,  ///< an error frame on the bus at `start_ns` (no filter)
  kBusOff,      ///< no transmission in [start_ns, end_ns): frames sent then are lost
  kBabble,      ///< a babbling node sends `frame` back to back in [start_ns, end_ns)
};

/// True for the actions that act on matching frames (drop, delay, corrupt); the others act at
/// a time (error-frame, bus-off, babble) and have no filter, count or probability.
constexpr bool acts_on_frames(FaultAction a) noexcept {
  return a == FaultAction::kDrop || a == FaultAction::kDelay || a == FaultAction::kCorrupt;
}

/// FaultRule::probability_ppm of a rule that affects every matching frame (and the maximum).
inline constexpr std::uint32_t kProbabilityPpmAll = 1'000'000;

struct FaultRule {
  FaultAction action = FaultAction::kDrop;
  std::uint8_t byte_index = 0;
  std::uint32_t filter_id = 0;
  std::uint32_t filter_mask = 0;  ///< 0 matches every frame
  std::int64_t start_ns = 0;      ///< bus time the rule becomes active
  std::int64_t end_ns = INT64_MAX;
  std::int64_t value = 0;       ///< delay ns, or XOR mask
  std::uint32_t max_count = 0;  ///< frames affected at most (0: unlimited)
  /// Drop, delay, corrupt: parts per million of the matching frames affected, decided per frame
  /// by the rule's own PRNG (fault_rules.hpp); kProbabilityPpmAll (the default): every one.
  std::uint32_t probability_ppm = kProbabilityPpmAll;
  std::uint64_t seed = 0;  ///< seeds that PRNG: the same frames and seed, the same decisions
  CanFrame frame;          ///< kBabble: the frame the babbling node sends
};

/// "drop", "delay", ... as zenith-canbus-ctl spells them; "unknown" for other values.
const char* fault_action_name(FaultAction a) noexcept;

/// Why the daemon would refuse `rule` (a probability above 1e6 ppm, or a probability on an
/// action that does not act on frames), or empty when it is acceptable.
std::string fault_rule_error(const FaultRule& rule);

/// One statistics record: per identifier (kind 0), per client (kind 1), or the bus (kind 2).
struct StatsRecord {
  std::uint8_t kind = 0;
  std::uint32_t id = 0;
  std::uint64_t frames = 0;
  std::uint64_t bits = 0;
  std::uint64_t dropped = 0;    ///< by faults or bus-off
  std::uint64_t overruns = 0;   ///< deliveries lost (observer too slow)
  std::int64_t busy_ns = 0;     ///< kind 2: time the bus was busy
  std::int64_t elapsed_ns = 0;  ///< kind 2: bus time since start
  char name[32] = {};           ///< kind 1: client name
};

struct WireMessage {
  MsgType type = MsgType::kHello;
  std::uint8_t flags = 0;
  std::uint16_t n = 0;
  std::uint32_t reserved = 0;
  std::int64_t t_ns = 0;
  std::int64_t arg = 0;
  CanFrame frame;
  char name[32] = {};
  union {
    CanFilter filters[kMaxFilters];
    FaultRule fault;
    StatsRecord stats;
  };
  WireMessage() : filters{} {}
};

/// Bytes worth sending for a message: the payload union only when the type carries one.
std::size_t wire_size(const WireMessage& m) noexcept;

/// True when `len` bytes received (from a socket or a ring) make a whole message of its type.
bool is_well_formed(const WireMessage& m, std::size_t len) noexcept;

/// Sends one message; MSG_DONTWAIT when `nonblocking`. Returns 0, or the errno.
int send_message(int fd, const WireMessage& m, bool nonblocking) noexcept;

/// Sends up to `count` messages in one sendmmsg call; `sent` says how many went. Returns 0, or
/// the errno of the first message that did not go (EAGAIN when the socket is full).
int send_messages(int fd, const WireMessage* const* messages, std::size_t count, bool nonblocking,
                  std::size_t& sent) noexcept;

/// Receives up to `capacity` messages in one recvmmsg call, waiting for the first unless
/// `nonblocking`. `received` says how many; the return value is as for receive_message.
int receive_messages(int fd, WireMessage* messages, std::size_t capacity, bool nonblocking,
                     std::size_t& received) noexcept;

/// Sends one message with file descriptors (SCM_RIGHTS). Returns 0, or the errno.
int send_message_with_fds(int fd, const WireMessage& m, const int* fds, std::size_t count) noexcept;

/// Receives one message (blocking) and up to `max_fds` descriptors passed with it (close-on-
/// exec); `received_fds` says how many. Returns as receive_message.
int receive_message_with_fds(int fd, WireMessage& m, int* fds, std::size_t max_fds,
                             std::size_t& received_fds) noexcept;

/// Receives one message (blocking unless `nonblocking`). Returns 0, EAGAIN, ECONNRESET for an
/// orderly close, EPROTO for a malformed message, or the errno.
int receive_message(int fd, WireMessage& m, bool nonblocking) noexcept;

/// The daemon's socket: SOCK_SEQPACKET, close-on-exec, bound to `path` (mode 0600) and
/// listening. Returns it, or -1 with errno set. Made by the daemon itself, or by whoever starts
/// it and hands it over (zenith-canbus --listen-fd).
int listen_on_socket_path(const std::string& path, bool nonblocking) noexcept;

}  // namespace zenith::can::sim
