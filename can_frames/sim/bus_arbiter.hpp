// The built-in bus's rules for what goes on the wire next, in one place for both time modes:
// the real-time bus (real_time_bus.cpp) and the virtual-time scheduler (shared_timeline.cpp)
// each gather their candidates and keep their own storage, and ask a BusArbiter.
//
// The rules, at bus time `now` with the wire free: an error frame whose rule is due goes first.
// Under a bus-off, every candidate due now is lost. Otherwise the candidates due now (each
// client's oldest frame, delayed frames come due) and a babbling node compete: the lowest
// arbitration key wins, then the lower client name, then the lower connection number; at a
// full tie, the first offered. The winner then meets the frame-acting fault rules, in the order
// they were added: it is corrupted, dropped (it occupies the bus but reaches nobody) or held
// back for a delay, after which the wire is free again at `now`.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "can_frames/bus/can_frame.hpp"
#include "can_frames/sim/fault_rules.hpp"

namespace zenith::can::sim {

/// A frame that could go on the wire: a client's oldest, or a delayed one.
struct BusCandidate {
  CanFrame frame;
  std::int64_t ready_ns = 0;    ///< due from then on
  std::uint32_t client_id = 0;  ///< its sender's connection number; 0: the babbling node
  std::string_view name;        ///< its sender's name; empty once the sender has left
  bool delayed = false;         ///< a delay rule has held it back already
};

/// A frame starting on the wire.
struct BusTransmission {
  CanFrame frame;  ///< as it goes: corrupted by the rules that act on it
  int bits = 0;
  std::int64_t duration_ns = 0;
  bool drop = false;  ///< it occupies the bus but reaches nobody
};

/// What happens to the winner of an arbitration.
struct BusDecision {
  enum class Outcome : std::uint8_t {
    kIdle,      ///< nothing due: the wire stays free
    kTransmit,  ///< `transmission` starts now
    kHold,      ///< a delay rule holds `transmission.frame` back until `hold_until_ns`
  };
  Outcome outcome = Outcome::kIdle;
  bool babble = false;  ///< the winner is the babbling node, not the best offer
  BusTransmission transmission;
  std::int64_t hold_until_ns = 0;
};

/// One arbitration at `now`: construct, take_error_frame(), offer() each candidate, decide().
/// The fault rules it is given are advanced (their PRNGs, counts, error frames fired).
class BusArbiter {
 public:
  enum class Offer : std::uint8_t {
    kNotDue,  ///< sent for later: it waits
    kLost,    ///< the bus is off: the caller drops it (for a client's oldest, its whole queue)
    kLeads,   ///< the best so far
    kBeaten,  ///< an earlier offer is better
  };

  BusArbiter(std::span<ActiveFault> faults, std::int64_t now_ns, std::int64_t bitrate_bps) noexcept;

  /// An error frame whose rule is due goes on the wire before anything (once per rule).
  std::optional<BusTransmission> take_error_frame() noexcept;
  Offer offer(const BusCandidate& c) noexcept;
  /// The babbling node (when `participants`: it needs a node to acknowledge) against the
  /// leading offer, and the fault rules applied to the winner.
  BusDecision decide(bool participants) noexcept;
  bool bus_off() const noexcept { return bus_off_; }

 private:
  bool better(const BusCandidate& c) const noexcept;
  BusTransmission transmission(const CanFrame& frame, bool drop) const noexcept;

  std::span<ActiveFault> faults_;
  std::int64_t now_ns_;
  std::int64_t bitrate_bps_;
  bool bus_off_ = false;
  std::optional<BusCandidate> best_;
};

}  // namespace zenith::can::sim
