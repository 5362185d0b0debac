// zenith-canbus, the built-in CAN bus: a daemon that connects clients over Unix sockets with
// vcan's semantics (every frame to every other node, optional own echo) plus what vcan lacks:
// bitrate with exact frame lengths, arbitration by identifier, bus load and per-identifier
// statistics, fault injection at run time, and lockstep virtual time.
//
// Virtual time is a conservative discrete-event scheduler: time stands still while any
// participant runs; when all are blocked (in receive or sleep_until), time advances to the next
// event (a frame's end of transmission, a client's wake-up, a delayed frame, a fault) and
// delivers it. Ties are broken by fixed rules (frame end before wake-ups; arbitration by
// identifier, then client name), so the same inputs give the same frames and timestamps, bit for
// bit, under any machine load. The scheduler runs in the participants themselves, over a
// shared arena the daemon lays out (shared_timeline.hpp); the daemon joins and drops clients.
//
// Real-time transport: a client connects over the Unix socket; participants and observers then
// talk through shared-memory rings with futex doorbells (shm_channel.hpp). The daemon waits on
// its one doorbell for all of them, and looks at the sockets (joins, hang-ups, control) when a
// control client hints so and every few milliseconds. The daemon holds the connections
// (bus_daemon.cpp), hands frames to them (bus_daemon_delivery.cpp) and joins them to the shared
// timeline (bus_daemon_timeline.cpp); the real-time bus itself (queues, wire, faults, time) is a
// RealTimeBus (real_time_bus.hpp), and what goes on the wire next, in either time mode, is the
// arbiter's call (bus_arbiter.hpp).
#pragma once

#include <poll.h>

#include <atomic>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "can_frames/sim/real_time_bus.hpp"
#include "can_frames/sim/shared_timeline.hpp"
#include "can_frames/sim/shm_channel.hpp"
#include "can_frames/sim/wire_protocol.hpp"

namespace zenith::can::sim {

struct DaemonOptions {
  std::string socket_path;
  std::int64_t bitrate_bps = 1'000'000;
  bool virtual_time = false;
  bool verbose = false;  ///< client joins and leaves on stderr
  /// The clients' waits spin this long before sleeping (the daemon's advice; the daemon itself
  /// only spins to a precise deadline). Bounded: on two cores with three processes, spinning
  /// takes the CPU from the one that has work. kModeDefaultSpin: 50 µs in real time, 200 µs in
  /// virtual time, where the lockstep pair hands over to each other and nothing else needs the
  /// CPUs (docs/PERFORMANCE.md: a 640 s pass 7 % faster than with 50 µs, 4 % than with 500 µs).
  std::int64_t spin_ns = kModeDefaultSpin;
  static constexpr std::int64_t kModeDefaultSpin = -1;
  static constexpr std::int64_t kRealTimeSpinNs = 50'000, kVirtualTimeSpinNs = 200'000;
  /// Real time: wake this long before an end of transmission and spin to it (timer precision).
  std::int64_t timer_lead_ns = 40'000;
  /// A socket already bound to `socket_path` and listening (SOCK_SEQPACKET), made by whoever
  /// started the daemon: clients may connect before it is up, and wait in its backlog. -1: the
  /// daemon makes its own.
  int listen_fd = -1;
};

class BusDaemon {
 public:
  /// Creates the socket (and its private directory, mode 0700), or takes the one in
  /// `listen_fd`. Throws BusError with a message naming the path when it cannot.
  explicit BusDaemon(DaemonOptions options);
  ~BusDaemon();
  BusDaemon(const BusDaemon&) = delete;
  BusDaemon& operator=(const BusDaemon&) = delete;

  /// Serves until a control client sends kShutdown or request_stop() is called. Returns 0.
  int run();
  /// Async-signal-safe: makes run() return soon.
  void request_stop() noexcept;

 private:
  struct Client;

  // Connections and their messages (bus_daemon.cpp).
  std::int64_t real_now_ns() const noexcept;
  std::int64_t now_ns() const noexcept;
  void accept_client();
  void listen_on_socket();        // binds options_.socket_path
  void adopt_listening_socket();  // takes options_.listen_fd, checked
  bool poll_sockets();
  bool service_channels();
  void service_channel(Client& c);
  void read_socket(Client& c);
  void welcome(Client& c);
  void handle_message(Client& c, const WireMessage& m);
  void handle_hello(Client& c, const WireMessage& m);
  void handle_send(Client& c, const WireMessage& m);
  void handle_abort(Client& c);
  void handle_fault(Client& c, const WireMessage& m);
  void send_error(Client& c, const std::string& text);
  void drop_client(std::uint32_t id, const char* why);
  void drop_marked_clients();
  void log(const std::string& text) const;

  // What goes to the clients (bus_daemon_delivery.cpp).
  void queue_to(Client& c, const WireMessage& m);
  void flush(Client& c);
  void notify_clients();
  void ring_client(Client& c) noexcept;
  bool matches(const Client& c, const CanFrame& f) const;
  bool receives(const Client& c, std::uint32_t sender, const CanFrame& f) const;
  void deliver(const CanFrame& frame, std::uint32_t sender, std::int64_t end_ns);
  void send_stats(Client& c);
  void queue_statistics(Client& c, const SimBusStatistics& s);

  // Virtual time: the daemon's side of the shared timeline (bus_daemon_timeline.cpp).
  /// Takes the arena's lock, releasing it from a client that died holding it.
  void lock_timeline(std::optional<TimelineLock>& lock);
  void timeline_joined(Client& c, const WireMessage& hello);
  void timeline_left(Client& c);
  void send_timeline_stats(Client& c);

  DaemonOptions options_;
  int listen_fd_ = -1;
  std::atomic<bool> stop_{false};
  SharedMemory bell_memory_;
  BellPage* bell_page_ = nullptr;
  std::map<std::uint32_t, std::unique_ptr<Client>> clients_;
  std::uint32_t next_client_id_ = 1;
  std::vector<pollfd> poll_fds_;
  std::vector<std::uint32_t> poll_ids_;
  std::int64_t poll_interval_ns_ = 0;
  std::int64_t next_poll_ns_ = 0;
  bool any_to_drop_ = false;
  std::atomic<std::int32_t> ringer_cpu_{-1};  ///< our CPU if a client spins there, else -1
  SharedMemory timeline_memory_;              ///< virtual time only
  SharedTimeline timeline_;
  bool logged_start_ = false;
  std::int32_t waking_at_last_poll_ = 0;

  bool started_ = false;
  std::int64_t start_ns_ = 0;
  RealTimeBus bus_;  ///< real time only
};

}  // namespace zenith::can::sim
