// Where the CANopen master puts the frames it sends: the ACU's bus adapter, an array
// in tests. The master never blocks on it and never allocates through it.
#pragma once

#include <array>
#include <cstddef>

#include "can_frames/bus/can_frame.hpp"

namespace zenith::ctl::canopen {

struct FrameOutput {
  virtual ~FrameOutput() = default;
  /// Queues a frame for sending now. False when it could not be queued: the master counts it
  /// (MasterCounters::tx_failed) and recovers through its timeouts and the next cycle.
  virtual bool send(const can::CanFrame& frame) noexcept = 0;
};

/// Keeps up to Capacity frames in a fixed array; a full array refuses (send returns false).
template <std::size_t Capacity>
class ArrayFrameOutput final : public FrameOutput {
 public:
  bool send(const can::CanFrame& frame) noexcept override {
    if (size_ == Capacity) return false;
    frames_[size_++] = frame;
    return true;
  }
  std::size_t size() const noexcept { return size_; }
  const can::CanFrame& operator[](std::size_t i) const noexcept { return frames_[i]; }
  const can::CanFrame* begin() const noexcept { return frames_.data(); }
  const can::CanFrame* end() const noexcept { return frames_.data() + size_; }
  void clear() noexcept { size_ = 0; }

 private:
  std::array<can::CanFrame, Capacity> frames_{};
  std::size_t size_ = 0;
};

}  // namespace zenith::ctl::canopen
