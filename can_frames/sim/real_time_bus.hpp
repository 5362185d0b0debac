// The built-in bus in real time: what the participants have sent, delayed frames, the frame on
// the wire, the fault rules and the statistics, with time driven by the clients' send stamps.
// What goes on the wire next is the arbiter's call (bus_arbiter.hpp), as in virtual time; the
// daemon (bus_daemon.hpp) owns the connections and hands frames that start to their receivers.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "can_frames/bus/can_frame.hpp"
#include "can_frames/sim/bus_statistics.hpp"
#include "can_frames/sim/fault_rules.hpp"

namespace zenith::can::sim {

class RealTimeBus {
 public:
  /// A frame that starts: to its receivers, stamped with its end of transmission.
  using Deliver =
      std::function<void(const CanFrame& frame, std::uint32_t sender, std::int64_t end_ns)>;

  RealTimeBus() = default;
  RealTimeBus(std::int64_t bitrate_bps, std::int64_t start_ns) noexcept
      : bitrate_bps_(bitrate_bps), bus_free_ns_(start_ns) {}

  /// A participant (a node that sends) joins; its name breaks arbitration ties.
  void join(std::uint32_t client, std::string name);
  /// It has left: frames it queued still go out, as from a controller's transmit buffer.
  void leave(std::uint32_t client);
  /// Queues a frame sent at `ready_ns` (the sender's stamp).
  void send(std::uint32_t client, const CanFrame& frame, std::int64_t ready_ns);
  /// Frames the client has queued that have not started.
  std::size_t queued(std::uint32_t client) const;
  /// Takes back what has not started (an abort request), oldest first.
  std::vector<CanFrame> abort(std::uint32_t client);
  /// The client's frames the bus lost (to a bus-off).
  std::uint64_t dropped(std::uint32_t client) const;

  void add_fault(const FaultRule& rule) { faults_.emplace_back(rule); }
  void clear_faults() noexcept { faults_.clear(); }

  /// Runs the bus up to `now`: starts what is due, back to back from the senders' stamps.
  void advance(std::int64_t now, const Deliver& deliver);
  /// When the bus next has something to do, after `now` (INT64_MAX: when a client acts).
  std::int64_t next_event_ns(std::int64_t now) const;
  /// The bus's part of the statistics: per identifier, busy time, its losses.
  void add_statistics(SimBusStatistics& s) const;

 private:
  struct Pending {
    CanFrame frame;
    std::uint32_t client = 0;  ///< 0: the babbling node
    std::int64_t ready_ns = 0;
    bool delayed = false;
  };
  struct Sender {
    std::string name;
    std::deque<Pending> queue;
    std::uint64_t dropped = 0;
  };
  struct IdStats {
    std::uint64_t frames = 0, bits = 0, dropped = 0;
  };

  void try_start_transmission(std::int64_t now, const Deliver& deliver);
  void count_loss(const Pending& p, Sender* sender);
  std::int64_t earliest_ready_ns() const;
  Sender* sender(std::uint32_t client);

  std::int64_t bitrate_bps_ = 1'000'000;
  std::int64_t bus_free_ns_ = 0;  ///< when the last transmission ended
  std::map<std::uint32_t, Sender> senders_;
  std::vector<Pending> held_;  ///< delayed frames, and frames of senders that have left
  std::optional<std::int64_t> wire_end_ns_;  ///< the frame on the wire ends then
  std::vector<ActiveFault> faults_;          ///< in the order they were added (and applied)
  std::map<std::uint32_t, IdStats> id_stats_;
  std::int64_t busy_ns_ = 0;
  std::uint64_t bus_dropped_ = 0;
};

}  // namespace zenith::can::sim
