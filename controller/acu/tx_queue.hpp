// The ACU's frames waiting for the bus, in the order a CAN controller with one mailbox per frame
// would send them: lowest arbitration key first (an 11-bit identifier before the 29-bit ones
// with the same base), oldest first among equal identifiers. Fixed capacity, no allocation.
//
// Cyclic frames (SYNC, PDOs) carry state, not events: a newer one with the same identifier
// replaces the one still waiting (counted as superseded) instead of queueing behind it, so a
// starved bus never builds a backlog of stale targets and SYNCs.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "can_frames/bus/can_frame.hpp"

namespace zenith::ctl {

/// CAN arbitration order: the smaller key wins the bus.
constexpr std::uint32_t arbitration_key(const can::CanFrame& f) noexcept {
  if (f.flags & can::kFlagExtended) {
    return ((f.id >> 18) & 0x7FFu) << 19 | 1u << 18 | (f.id & 0x3FFFFu);
  }
  return (f.id & 0x7FFu) << 19;
}

/// SYNC and the RPDO/TPDO identifiers of CiA 301's predefined connection set: frames whose
/// latest value is all that matters.
bool is_cyclic_frame(const can::CanFrame& f) noexcept;

class TxQueue {
 public:
  static constexpr std::size_t kCapacity = 64;

  enum class Push : std::uint8_t { kQueued, kSuperseded, kFull };

  /// Queues a frame; a cyclic one replaces a waiting frame with the same identifier.
  Push push(const can::CanFrame& frame) noexcept;
  /// Queues again a frame that was sent before those waiting (withdrawn from the bus): ahead of
  /// frames with the same identifier; a cyclic one is dropped (kSuperseded) when a newer one of
  /// its identifier waits.
  Push push_again(const can::CanFrame& frame) noexcept;
  /// The frame to send next (the queue must not be empty).
  const can::CanFrame& front() const noexcept { return slots_[0].frame; }
  void pop_front() noexcept;

  bool empty() const noexcept { return size_ == 0; }
  std::size_t size() const noexcept { return size_; }

 private:
  struct Slot {
    can::CanFrame frame;
    std::uint32_t key = 0;
  };
  Push insert(const can::CanFrame& frame, std::uint32_t key, bool before_equal) noexcept;

  std::array<Slot, kCapacity> slots_{};  ///< sorted by key, in arrival order among equal keys
  std::size_t size_ = 0;
};

}  // namespace zenith::ctl
