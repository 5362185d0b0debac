// Where a slave node puts the frames it sends. The node calls emit_at with the bus-clock instant
// it meant to send the frame (a timer instant, or the timestamp of the frame it answers), so an
// integration that calls advance() late can still stamp each frame correctly.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "can_frames/bus/can_frame.hpp"

namespace zenith::plant::canopen {

struct FrameSink {
  virtual ~FrameSink() = default;
  virtual void emit(const can::CanFrame& frame) noexcept = 0;
  /// What the nodes call. The default forwards to emit() and drops the instant.
  virtual void emit_at(const can::CanFrame& frame, std::int64_t due_ns) noexcept {
    (void)due_ns;
    emit(frame);
  }
};

/// A frame as a node sent it: the frame and the instant it was due on the bus clock.
struct EmittedFrame {
  can::CanFrame frame;
  std::int64_t due_ns = 0;
};

/// A FrameSink that keeps up to Capacity frames in a fixed array (no allocation); frames beyond
/// the capacity are counted in dropped() and lost. For tests and for batching in the plant loop.
template <std::size_t Capacity>
class ArrayFrameSink final : public FrameSink {
 public:
  /// The instant recorded by emit() without one.
  static constexpr std::int64_t kNoDueTime = INT64_MIN;

  void emit(const can::CanFrame& frame) noexcept override { emit_at(frame, kNoDueTime); }
  void emit_at(const can::CanFrame& frame, std::int64_t due_ns) noexcept override {
    if (size_ < Capacity) {
      frames_[size_++] = EmittedFrame{frame, due_ns};
    } else {
      ++dropped_;
    }
  }

  std::size_t size() const noexcept { return size_; }
  bool empty() const noexcept { return size_ == 0; }
  std::size_t dropped() const noexcept { return dropped_; }
  const EmittedFrame& operator[](std::size_t i) const noexcept { return frames_[i]; }
  const EmittedFrame* begin() const noexcept { return frames_.data(); }
  const EmittedFrame* end() const noexcept { return frames_.data() + size_; }
  void clear() noexcept {
    size_ = 0;
    dropped_ = 0;
  }

 private:
  std::array<EmittedFrame, Capacity> frames_{};
  std::size_t size_ = 0;
  std::size_t dropped_ = 0;
};

}  // namespace zenith::plant::canopen
