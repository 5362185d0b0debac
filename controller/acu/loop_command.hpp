// Commands on their way from the DDS thread to the 10 ms loop. The DDS thread validates and
// prepares them (splines a program track: the expensive, allocating part) and pushes them into a
// fixed single-producer/single-consumer ring; the loop pops them without allocating or locking
// and applies each at its time. A full ring refuses the command (the sender gets a rejection).
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "controller/control/control_law.hpp"
#include "controller/tracking/tracking_config.hpp"

namespace zenith::ctl {

enum class LoopAction : std::uint8_t {
  kLaw,           ///< a control-law command: hold, point-to, stow, program track, mode
  kStop,          ///< stop motion, then disable the drives
  kEnable,        ///< enable the drives and hold
  kFaultReset,    ///< clear latched faults whose cause is gone, then re-enable
  kTrackingMode,  ///< the tracker's mode (only with the tracking receiver)
};

struct LoopCommand {
  std::uint64_t seq = 0;      ///< the sender's number (acks echo it)
  std::uint64_t arrival = 0;  ///< the DDS thread's count of commands handed over, from 1
  std::uint8_t kind = 0;      ///< AcuCommand.kind, for the acks
  std::int64_t at_ns = 0;     ///< applied at the first cycle whose SYNC is at or after it
  LoopAction action = LoopAction::kLaw;
  PreparedCommand prepared;                                                 ///< kLaw only
  tracking::TrackingMode tracking_mode = tracking::TrackingMode::kProgram;  ///< kTrackingMode
};

template <std::size_t Capacity>
class CommandRing {
  static_assert((Capacity & (Capacity - 1)) == 0, "power of two");

 public:
  /// Producer (DDS thread). False when full.
  bool push(LoopCommand&& command) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_.load(std::memory_order_acquire) >= Capacity) return false;
    slots_[tail % Capacity] = std::move(command);
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }
  /// Consumer (loop). Moves the oldest command out; false when empty.
  bool pop(LoopCommand& out) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_.load(std::memory_order_acquire)) return false;
    out = std::move(slots_[head % Capacity]);
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

 private:
  std::array<LoopCommand, Capacity> slots_{};
  std::atomic<std::uint64_t> head_{0}, tail_{0};
};

}  // namespace zenith::ctl
