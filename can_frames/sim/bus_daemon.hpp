// zenith-canbus, the built-in CAN bus: a daemon that connects clients over Unix sockets with
// vcan's semantics (every frame to every other node, optional own echo) plus what vcan lacks:
// bitrate with exact frame lengths, arbitration by identifier, bus load and per-identifier
// statistics, fault injection at run time, and lockstep virtual time.
//
// Virtual time is a conservative discrete-event scheduler: time stands still while any
// participant runs; when all are blocked (in receive or sleep_until), the daemon advances to
// the next event (a frame's end of transmission, a client's wake-up, a delayed frame, a fault)
// and delivers it. Ties are broken by fixed rules (frame end before wake-ups; arbitration by
// identifier, then client name), so the same inputs give the same frames and timestamps, bit for
// bit, under any machine load.
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "can_frames/sim/wire_protocol.hpp"

namespace zenith::can::sim {

struct DaemonOptions {
  std::string socket_path;
  std::int64_t bitrate_bps = 1'000'000;
  bool virtual_time = false;
  bool verbose = false;  ///< client joins and leaves on stderr
};

class BusDaemon {
 public:
  /// Creates the socket (and its private directory, mode 0700). Throws BusError with a message
  /// naming the path when it cannot.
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
  struct Pending {
    CanFrame frame;
    std::uint32_t client = 0;  ///< 0: the babbling node
    std::int64_t ready_ns = 0;
    bool delayed = false;
  };
  struct InFlight {
    CanFrame frame;
    std::uint32_t client = 0;
    std::int64_t end_ns = 0;
    bool drop = false;
  };
  struct IdStats {
    std::uint64_t frames = 0, bits = 0, dropped = 0;
  };

  std::int64_t real_now_ns() const noexcept;
  std::int64_t now_ns() const noexcept;
  void accept_client();
  void handle_message(Client& c, const WireMessage& m);
  void drop_client(std::uint32_t id, const char* why);
  void queue_to(Client& c, const WireMessage& m);
  void flush(Client& c);
  bool all_participants_blocked() const;
  std::size_t participant_count() const;
  void advance_virtual_time();
  void try_start_transmission(std::int64_t now);
  void finish_transmission();
  void wake_due_clients(std::int64_t now);
  std::int64_t next_event_ns() const;
  bool matches(const Client& c, const CanFrame& f) const;
  void send_stats(Client& c);
  void log(const std::string& text) const;

  DaemonOptions options_;
  int listen_fd_ = -1;
  int wake_pipe_[2] = {-1, -1};
  std::atomic<bool> stop_{false};
  std::map<std::uint32_t, std::unique_ptr<Client>> clients_;
  std::uint32_t next_client_id_ = 1;

  bool started_ = false;
  bool start_requested_ = false;
  std::int64_t expected_participants_ = 0;
  std::int64_t virtual_now_ns_ = 0;
  std::int64_t start_ns_ = 0;

  std::vector<Pending> held_;  ///< delayed frames, waiting for their ready time
  std::optional<InFlight> in_flight_;
  std::vector<FaultRule> faults_;
  std::vector<std::uint32_t> fault_counts_;
  std::vector<bool> error_frame_done_;

  std::map<std::uint32_t, IdStats> id_stats_;
  std::int64_t busy_ns_ = 0;
  std::uint64_t bus_dropped_ = 0;
};

}  // namespace zenith::can::sim
