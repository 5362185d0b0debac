// The built-in bus's client backend (`sim:PATH`): a Bus talking to zenith-canbus. It connects
// over the daemon's Unix socket, which then only tells each side the other is alive. In real
// time frames go through shared-memory rings with futex doorbells (shm_channel.hpp), its clock
// is CLOCK_MONOTONIC and it waits on its doorbell. In virtual time it has a slot in the bus's
// shared timeline (shared_timeline.hpp): sends go into the slot's queue, and every wait
// (receive, sleep_until) blocks there and, when it is the last to block, advances the bus's
// virtual clock itself; so the caller's code is the same in both.
//
// One thread may send while another receives (they use different rings); two threads must
// not send (or receive) on the same SimBus at once.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "can_frames/bus/bus.hpp"
#include "can_frames/sim/bus_statistics.hpp"
#include "can_frames/sim/doorbell.hpp"
#include "can_frames/sim/shared_timeline.hpp"
#include "can_frames/sim/shm_channel.hpp"
#include "can_frames/sim/wire_protocol.hpp"

namespace zenith::can::sim {

class SimBus final : public Bus {
 public:
  /// Connects to the daemon at socket_path. Throws BusError.
  /// In virtual time a participant holds the bus clock whenever it is not blocked in receive()
  /// or sleep_until(): keep calling them, or destroy the SimBus to leave.
  /// `observer`: receive every frame without ever holding back virtual time (a bus monitor);
  /// an observer cannot send, and its clock() is real time (frames keep their bus timestamps).
  SimBus(const std::string& socket_path, const BusOptions& options, bool observer = false);
  ~SimBus() override;
  SimBus(const SimBus&) = delete;
  SimBus& operator=(const SimBus&) = delete;

  /// Never blocks. kBufferFull (counted in tx_dropped) when the ring to the daemon is full; in
  /// virtual time that is after about 3000 frames sent at one instant, whatever the daemon's
  /// speed, so that runs stay deterministic.
  BusStatus send(const CanFrame& frame) noexcept override;
  BusStatus receive(TimedFrame& out, std::int64_t deadline_ns) noexcept override;
  /// Real time: asks the daemon, which sends back what it still queues (a moment later, through
  /// receive). Virtual time: at once, since nobody arbitrates while we run.
  bool abort_pending() noexcept override;
  bool can_abort() const noexcept override { return !observer_; }
  BusStatus set_filters(std::span<const CanFilter> filters) noexcept override;
  BusStats stats() const noexcept override { return stats_; }
  /// How long its waits spin before they sleep: the daemon's advice (zenith-canbus --spin-us;
  /// 0 for an observer, or on one CPU).
  std::int64_t spin_ns() const noexcept { return spin_ns_; }
  /// Virtual time on one CPU (this thread's affinity when it opened the bus): its waits yield
  /// the CPU to the participant whose turn it is before they sleep (doorbell.hpp).
  bool yields_while_waiting() const noexcept { return yield_wait_; }
  Clock& clock() noexcept override { return clock_; }
  const std::string& uri() const noexcept override { return uri_; }

  bool virtual_time() const noexcept { return virtual_; }

  /// Virtual time: only frames matching these wake a receive() blocked on the daemon; others
  /// (still subject to set_filters) queue and are returned first, in order, once something
  /// wakes it or its deadline passes. Saves a wake-up per frame for a node that acts on SYNC
  /// only. Empty (the default): every frame wakes. No effect in real time.
  /// `quiet`: other nodes' frames that never wake it even when a filter matches them
  /// (QuietFrame: identifier, length, first data byte), at most kMaxQuietFrames; they queue
  /// likewise. Each call sets both.
  BusStatus set_wake_filters(std::span<const CanFilter> filters,
                             std::span<const QuietFrame> quiet = {}) noexcept;

 private:
  class SimClock final : public Clock {
   public:
    explicit SimClock(SimBus& bus) : bus_(bus) {}
    std::int64_t now_ns() noexcept override;
    BusStatus sleep_until(std::int64_t t_ns) noexcept override;

   private:
    SimBus& bus_;
  };

  BusStatus push(const WireMessage& m) noexcept;
  // Virtual time: the slot, and whether we are still in it.
  TimelineSlot& my_slot() const noexcept { return timeline_.slot(slot_); }
  bool slot_lost() const noexcept;
  BusStatus observe(TimedFrame& out, std::int64_t deadline_ns) noexcept;
  void wait_in_slot(std::uint32_t key, std::int64_t deadline_ns) noexcept;
  // Takes the next message from the daemon, if any.
  bool take(WireMessage& m) noexcept;
  // Waits on our doorbell until it rings or the deadline; checks now and then that the daemon
  // still lives (its socket), since a dead daemon rings no bell.
  void wait_for_daemon(std::uint32_t key, std::int64_t deadline_ns) noexcept;
  // Real time: waits, precisely, until `t_ns` (a frame's end of transmission) or the bell.
  void wait_for_wire(std::uint32_t key, std::int64_t t_ns) noexcept;
  bool daemon_gone() noexcept;
  // Virtual time: blocks in our slot (advancing the timeline if we are the last to block) until
  // woken. Every frame delivered meanwhile, the waking one last, goes to the local queue. kOk
  // when a frame woke us, kTimeout at t_ns or earlier when our queue was half full.
  BusStatus block_until(std::int64_t t_ns, bool frame_wakes) noexcept;
  void note_frame(const WireMessage& m) noexcept;
  void note_entry(const RxEntry& e) noexcept;  ///< the same for a frame from our slot
  bool queue_push(const TimedFrame& f) noexcept;
  bool queue_pop(TimedFrame& f) noexcept;

  std::string uri_;
  int fd_ = -1;
  bool virtual_ = false;
  bool observer_ = false;
  bool closed_ = false;
  std::int64_t virtual_now_ns_ = 0;
  SimClock clock_{*this};
  BusStats stats_;
  SharedMemory bell_memory_, channel_memory_;
  Doorbell* daemon_bell_ = nullptr;
  std::atomic<std::int32_t>* waking_ = nullptr;
  const std::atomic<std::int32_t>* daemon_cpu_ = nullptr;
  ChannelEnd channel_;
  SharedMemory timeline_memory_;
  SharedTimeline timeline_;  ///< valid on a virtual-time bus (observers too)
  std::uint32_t slot_ = kNoSlot, client_id_ = 0;
  std::int64_t spin_ns_ = 0;
  bool yield_wait_ = false;
  // Frames that arrived while we slept (virtual time): a fixed ring.
  static constexpr std::size_t kQueueCapacity = 8192;
  std::array<TimedFrame, kQueueCapacity> queue_{};
  std::size_t queue_head_ = 0, queue_size_ = 0;
  WireMessage scratch_;  // reused for sends: no per-frame zeroing of the whole message
  // Real time: the next frame for us, on the wire until its end of transmission (due_.t_ns);
  // the daemon hands it over as it starts.
  TimedFrame due_{};
  bool has_due_ = false;
  std::int64_t timer_lead_ns_ = 0;
};

/// The bus is the built-in one in virtual time: a participant whose clock is the bus's, not the
/// wall's (SocketCAN and the built-in bus in real time: false).
inline bool in_virtual_time(const Bus& bus) noexcept {
  const auto* sim = dynamic_cast<const SimBus*>(&bus);
  return sim != nullptr && sim->virtual_time();
}

/// A control connection to zenith-canbus: start virtual time, inject faults, read statistics,
/// shut the daemon down. Not a participant: it never holds back virtual time.
class SimBusControl {
 public:
  explicit SimBusControl(const std::string& socket_path);  ///< throws BusError
  ~SimBusControl();
  SimBusControl(const SimBusControl&) = delete;
  SimBusControl& operator=(const SimBusControl&) = delete;

  /// Virtual time starts once `expected_participants` participants have joined.
  void start(int expected_participants);
  /// Adds a fault rule. Throws BusError, without sending it, for a rule the daemon would refuse
  /// (fault_rule_error: a probability above 1e6 ppm, or one on error-frame/bus-off/babble).
  void add_fault(const FaultRule& rule);
  void clear_faults();
  SimBusStatistics statistics();  ///< throws BusError if the daemon went away
  void shutdown();

 private:
  void send(const WireMessage& m);
  std::string path_;
  int fd_ = -1;
  std::uint32_t client_id_ = 0;
  SharedMemory bell_memory_;  // to tell the daemon a message waits on the socket
  SharedMemory timeline_memory_;
  SharedTimeline timeline_;  ///< virtual time: start, faults and statistics act on it directly
};

/// Connects a SOCK_SEQPACKET socket to the daemon and exchanges HELLO/WELCOME; the WELCOME's
/// descriptors (up to max_fds) land in fds, their number in received_fds. Throws BusError.
int connect_to_daemon(const std::string& socket_path, const WireMessage& hello,
                      WireMessage& welcome, int* fds, std::size_t max_fds,
                      std::size_t& received_fds);

}  // namespace zenith::can::sim
