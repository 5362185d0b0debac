// The built-in bus's virtual time, run by its participants themselves (docs/can-bus.md,
// "virtual time"). The scheduler's whole state lives in one shared-memory arena that the daemon
// lays out and every client maps: the clock, the frame on the wire, delayed frames, fault rules,
// statistics, and a slot per client with its filters, its wait, and its transmit and receive
// queues. A participant that blocks takes the arena's lock and, when every participant is
// blocked, advances time itself until it wakes somebody: itself (its own timer, no hand-over at
// all) or another participant, which typically spins on its own CPU and is running again within
// a microsecond. The daemon only joins and drops clients; it is not on the path of a hand-over.
//
// Why: on this project's machines a futex hand-over to a sleeping process costs 7-8 µs and a
// system call about 1 µs, a hand-over to a spinning one 0.2-0.3 µs (docs/PERFORMANCE.md). With
// the daemon in between, every participant wake-up was two hand-overs among three threads on two
// CPUs; now it is at most one, between two threads. The rules are the daemon's old ones, so the
// same inputs still give the same frames and timestamps, bit for bit.
//
// Trust: every client can write the whole arena. The built-in bus is a test bench's bus between
// cooperating processes of one user (its socket directory is private); a client that scribbles
// on the arena can break the run, as a faulty node can break a real bus.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "can_frames/bus/bus.hpp"
#include "can_frames/bus/can_frame.hpp"
#include "can_frames/sim/bus_statistics.hpp"
#include "can_frames/sim/doorbell.hpp"
#include "can_frames/sim/fault_rules.hpp"
#include "can_frames/sim/pod_ring.hpp"
#include "can_frames/sim/wire_protocol.hpp"

namespace zenith::can::sim {

inline constexpr std::uint32_t kTimelineMagic = 0x4C54495A;  // "ZITL"
inline constexpr std::uint32_t kTimelineVersion = 2;
inline constexpr std::uint32_t kMaxSlots = 32;
inline constexpr std::uint32_t kNoSlot = 0xFFFFFFFF;
/// Frames a client can have waiting for the bus (a CAN controller's transmit FIFO, generously).
inline constexpr std::size_t kSlotTxCapacity = 4096;
/// Frames delivered to a blocked client before it reads them; beyond, they are counted as
/// overruns (an observer that reads too slowly, or a participant that sleeps through a flood).
inline constexpr std::size_t kSlotRxCapacity = 8192;
inline constexpr std::size_t kMaxHeldFrames = 1024;
inline constexpr std::size_t kMaxFaultRules = 256;
inline constexpr std::size_t kExtendedStatsCapacity = 1024;
/// The lock holder's tag: the daemon's, and a client's (its connection number, so that the
/// daemon can tell that a client died holding the lock).
inline constexpr std::uint32_t kDaemonLockTag = 0xFFFF;
constexpr std::uint32_t client_lock_tag(std::uint32_t client_id) noexcept {
  return 0x10000u + client_id;
}

/// A frame that never wakes its receiver in virtual time, even when a wake filter matches it:
/// its identifier under `mask`, its length and its first data byte. Lets a node sleep through
/// frames that only confirm what it knows (a heartbeat saying operational), read with their
/// timestamps at its next wake-up.
struct QuietFrame {
  std::uint32_t id = 0;
  std::uint32_t mask = 0x7FF;
  std::uint8_t len = 1;
  std::uint8_t data0 = 0;
};
inline constexpr std::size_t kMaxQuietFrames = 8;

struct TxEntry {
  CanFrame frame;
  std::int64_t ready_ns = 0;
};

enum RxFlags : std::uint32_t {
  kRxWakes = 1,  ///< the frame that ended the receiver's wait
  kRxOwn = 2,    ///< the receiver sent it (kHelloReceiveOwn)
};

struct RxEntry {
  CanFrame frame;
  std::int64_t t_ns = 0;
  std::uint32_t flags = 0;  ///< RxFlags
  std::uint32_t overruns = 0;
};

enum class SlotState : std::uint32_t { kFree = 0, kActive };

struct alignas(64) TimelineSlot {
  // What the scheduler reads for every slot at every step, in one cache line: the slots are
  // written from two CPUs by turns, and each line that moves costs a transfer.
  std::atomic<SlotState> state{SlotState::kFree};
  std::uint32_t client_id = 0;  ///< the daemon's connection number (arbitration's last tie-break)
  std::uint8_t flags = 0;       ///< HelloFlags
  std::uint16_t n_filters = 0, n_wake_filters = 0;
  /// Virtual time: waiting in receive() or sleep_until() until wake_ns (or a matching frame).
  std::atomic<std::uint32_t> blocked{0};
  std::uint32_t wake_on_frame = 0;
  std::int64_t wake_ns = 0;
  /// Set by the owner when it sends, cleared by the scheduler when it finds the queue empty:
  /// arbitration looks into the queues of the slots that have something only.
  std::uint32_t tx_pending = 0;
  // The rest.
  alignas(64) char name[32] = {};
  std::uint64_t tx_frames = 0, rx_frames = 0, overruns = 0, dropped = 0;
  CanFilter filters[kMaxFilters] = {};
  CanFilter wake_filters[kMaxFilters] = {};  ///< none: every delivered frame wakes
  std::uint16_t n_quiet = 0;
  QuietFrame quiet[kMaxQuietFrames] = {};  ///< others' frames that never wake (own ones do)
  Doorbell bell;  ///< rung when it is woken (participant) or has frames to read (observer)
  PodRing<TxEntry, kSlotTxCapacity> tx;
  PodRing<RxEntry, kSlotRxCapacity> rx;

  bool participant() const noexcept {
    return state.load(std::memory_order_relaxed) == SlotState::kActive &&
           !(flags & (kHelloObserver | kHelloControl));
  }
};

struct IdStatsEntry {
  std::uint32_t id = 0;
  std::uint32_t used = 0;
  std::uint64_t frames = 0, bits = 0, dropped = 0;
};

struct HeldFrame {
  CanFrame frame;
  std::uint32_t slot = kNoSlot;  ///< kNoSlot: the babbling node, or a client that has left
  std::uint32_t client_id = 0;
  std::int64_t ready_ns = 0;
  std::uint32_t delayed = 0;
};

struct TimelineHeader {
  std::uint32_t magic = kTimelineMagic;
  std::uint32_t version = kTimelineVersion;
  std::int64_t bitrate_bps = 1'000'000;
  std::int64_t spin_ns = 0;  ///< the daemon's advice for the participants' waits
  alignas(64) std::atomic<std::uint32_t> lock{0};  ///< 0, or the holder's tag
  std::atomic<std::uint32_t> lock_sleepers{0};
  alignas(64) std::atomic<std::int64_t> now_ns{0};
  std::atomic<std::uint32_t> closed{0};  ///< the daemon ended
  std::atomic<std::int32_t> waking{0};   ///< threads woken from FUTEX_WAIT not yet running
  std::uint32_t started = 0, start_requested = 0, stalled = 0;
  std::int64_t expected_participants = 0;
  std::uint32_t joining = 0;     ///< connections that have not said who they are (they hold time)
  std::uint32_t slots_used = 0;  ///< slots at or above this index are free (scans stop here)
  std::uint64_t progress = 0;
  // The frame on the wire.
  std::uint32_t in_flight = 0;
  HeldFrame wire;  ///< ready_ns is its end of transmission, delayed its drop flag
  std::uint32_t n_held = 0;
  HeldFrame held[kMaxHeldFrames];  ///< delayed frames, and frames of clients that have left
  std::uint64_t held_overflow = 0;
  std::uint32_t n_faults = 0;
  ActiveFault faults[kMaxFaultRules];
  std::int64_t busy_ns = 0;
  std::uint64_t bus_dropped = 0;
  IdStatsEntry standard_ids[2048];
  IdStatsEntry extended_ids[kExtendedStatsCapacity];
  std::uint64_t extended_stats_overflow = 0;
};

struct TimelineArena {
  TimelineHeader header;
  TimelineSlot slots[kMaxSlots];
};

/// A process's view of the arena. The scheduling functions must be called with the lock held
/// (TimelineLock); the accessors are plain.
class SharedTimeline {
 public:
  SharedTimeline() = default;
  explicit SharedTimeline(TimelineArena* arena) noexcept : a_(arena) {}
  static std::size_t bytes() noexcept { return sizeof(TimelineArena); }
  /// Lays out a fresh arena in zeroed memory (the daemon).
  static SharedTimeline create(void* zeroed_memory, std::int64_t bitrate_bps,
                               std::int64_t spin_ns) noexcept;
  /// Checks an arena a client was given; throws BusError naming `what` when it looks wrong.
  static SharedTimeline attach(void* memory, std::size_t size, const std::string& what);

  bool valid() const noexcept { return a_ != nullptr; }
  TimelineHeader& header() const noexcept { return a_->header; }
  TimelineSlot& slot(std::uint32_t i) const noexcept { return a_->slots[i]; }

  // --- with the lock held ---
  /// A slot for a client that said HELLO, or kNoSlot when all are taken.
  std::uint32_t join(std::uint32_t client_id, const WireMessage& hello) noexcept;
  /// The client has left or died: it holds time no more; frames it queued still go out (as
  /// delayed frames do). The slot is free again at once.
  /// Nothing when the slot has gone to another client meanwhile.
  void leave(std::uint32_t slot, std::uint32_t client_id) noexcept;
  /// Start once `expected` participants have joined (a control client).
  void request_start(std::int64_t expected) noexcept;
  /// False when the table is full.
  bool add_fault(const FaultRule& rule) noexcept;
  void clear_faults() noexcept;
  /// Advances virtual time while every participant is blocked; wakes who is due. Returns true
  /// when it started virtual time just now.
  bool advance() noexcept;
  /// Rings every observer with frames to read (after an advance that left time standing).
  void ring_observers() noexcept;
  /// Statistics as a control client reads them.
  SimBusStatistics statistics() const;
  std::size_t participant_count() const noexcept;

 private:
  bool all_participants_blocked() const noexcept;
  void try_start_transmission(std::int64_t now) noexcept;
  void drop_queue(TimelineSlot& s) noexcept;
  void count_loss(const HeldFrame& f) noexcept;
  void finish_transmission() noexcept;
  void wake_due(std::int64_t now) noexcept;
  void wake(TimelineSlot& s) noexcept;
  std::int64_t next_event_ns() const noexcept;
  bool receives(const TimelineSlot& s, std::uint32_t sender, const CanFrame& f) const noexcept;
  void deliver(TimelineSlot& s, const CanFrame& f, std::int64_t t_ns, std::uint32_t flags) noexcept;
  IdStatsEntry* id_stats(std::uint32_t id) noexcept;
  void hold(const HeldFrame& f) noexcept;
  TimelineSlot* owner(const HeldFrame& f) const noexcept;

  TimelineArena* a_ = nullptr;
};

/// The arena's lock: spins (holds last microseconds), then yields. A holder that died is
/// released by the daemon (force_release), which then says so.
class TimelineLock {
 public:
  TimelineLock(const SharedTimeline& t, std::uint32_t tag) noexcept;
  /// Tries for about `patience_ns` of wall time; `locked()` says whether it got the lock.
  TimelineLock(const SharedTimeline& t, std::uint32_t tag, std::int64_t patience_ns) noexcept;
  bool locked() const noexcept { return locked_; }
  ~TimelineLock();
  TimelineLock(const TimelineLock&) = delete;
  TimelineLock& operator=(const TimelineLock&) = delete;

 private:
  bool acquire(std::uint32_t tag, std::int64_t patience_ns) noexcept;
  std::atomic<std::uint32_t>& word_;
  bool locked_ = false;
};

/// The daemon: releases the lock if `tag` holds it (its client died). True if it did.
bool force_release(const SharedTimeline& t, std::uint32_t tag) noexcept;

}  // namespace zenith::can::sim
