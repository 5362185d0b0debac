// The ACU's frames to the bus in priority order, as a CAN controller's mailboxes send them.
//
// Both backends are FIFOs per node: the built-in bus keeps each node's frames in order, and
// SocketCAN's queue and driver send in the order written. A SYNC handed to either behind drive
// RPDOs that lose arbitration waits for all of them. The transmitter therefore keeps its frames
// in a TxQueue (lowest identifier first) and hands the bus a frame only behind frames it does
// not beat, so that the FIFO's order is the priority order; the own-frame echo of a frame
// (BusOptions::receive_own_frames, TimedFrame::own on both backends) frees its place.
//
// - Where the bus cannot withdraw a frame (SocketCAN), at most `window` frames are unconfirmed
//   (1 by default): a SYNC then waits for at most the one frame already in the controller, but
//   for as long as that one loses arbitration (to a node saturating the bus, for instance).
// - Where it can (Bus::abort_pending: the built-in bus, as a controller's transmit abort
//   request does), up to kMaxWindow go together, and a frame that beats one of them has them
//   withdrawn: they come back (TimedFrame::aborted), it goes first, they follow. That is the
//   mailbox behaviour: a SYNC never waits behind a frame of lower priority that has not started.
//
// An echo that never comes (a frame lost to a bus fault, a bus-off) must not stop the ACU. A
// frame is taken as gone when the bus carries a frame of another node that it would have beaten
// in arbitration, more than kArbitrationProofNs after it was handed over, or when a frame handed
// after it is echoed (all counted as echo_lost). Unconfirmed for kEchoTimeoutNs, it is either
// starved or lost: where the bus can withdraw frames they are withdrawn, and what does not come
// back within kArbitrationProofNs was lost; elsewhere it is taken as lost.
//
// Window 0: the bus echoes nothing, or the caller wants the order of sending: every frame goes
// to the bus at once. Nothing here allocates, blocks or throws.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "can_frames/bus/bus.hpp"
#include "controller/acu/tx_queue.hpp"
#include "controller/canopen/frame_output.hpp"

namespace zenith::ctl {

struct TransmitterCounters {
  std::uint64_t sent = 0;        ///< handed to the bus (again after an abort: counted again)
  std::uint64_t failed = 0;      ///< refused: the queue full, or the bus refused it
  std::uint64_t superseded = 0;  ///< replaced by a newer frame of the same identifier unsent
  std::uint64_t aborted = 0;     ///< withdrawn from the bus for a frame of higher priority
  std::uint64_t echo_lost = 0;   ///< handed over, never confirmed by their echo
  std::size_t waiting_peak = 0;  ///< most frames waiting at once
};

class BusTransmitter final : public canopen::FrameOutput {
 public:
  static constexpr std::size_t kMaxWindow = 8;
  /// A classic frame lasts at most 160 us at 1 Mbit/s; with room for the controller's latency.
  static constexpr std::int64_t kArbitrationProofNs = 500'000;
  static constexpr std::int64_t kEchoTimeoutNs = 10'000'000;  ///< one cycle
  static constexpr std::int64_t kNever = INT64_MAX;

  /// `window`: unconfirmed frames a bus that cannot withdraw them may hold (1 .. kMaxWindow),
  /// or 0: no echoes, every frame at once.
  BusTransmitter(can::Bus& bus, std::size_t window) noexcept;
  /// Never withdraw frames, even where the bus could (what SocketCAN does: for comparison).
  void disable_abort() noexcept { abort_supported_ = false; }
  /// Before the first frame only (once the bus's echo is known).
  void set_window(std::size_t window) noexcept {
    window_ = window < kMaxWindow ? window : kMaxWindow;
  }

  /// Queues the frame and sends what the window allows. False only when the queue is full.
  bool send(const can::CanFrame& frame) noexcept override;
  /// Our frame back from the bus (sent, or withdrawn: TimedFrame::aborted): its slot is free.
  void on_own_frame(const can::TimedFrame& echo) noexcept;
  /// Another node's frame: proof that an unconfirmed frame of ours is not pending any more?
  void on_other_frame(const can::TimedFrame& frame) noexcept;
  /// Gives up on frames unconfirmed for kEchoTimeoutNs (on the bus clock), and sends what then
  /// fits (or what the bus refused as full before). Every other call does the same.
  void poll() noexcept;
  /// When poll() has something to do (kNever when nothing waits for the window).
  std::int64_t next_timeout_ns() const noexcept;
  /// Everything still queued to the bus at once, the window ignored (before the ACU exits).
  void flush() noexcept;

  /// Frames are waiting for the window (an echo must come for them to move).
  bool blocked() const noexcept { return !queue_.empty(); }
  std::size_t waiting() const noexcept { return queue_.size(); }
  std::size_t unconfirmed() const noexcept { return in_flight_count_; }
  std::size_t window() const noexcept { return window_; }
  /// Frames are withdrawn for a better one (the bus can, and disable_abort was not called).
  bool can_abort() const noexcept { return abort_supported_; }
  const TransmitterCounters& counters() const noexcept { return counters_; }

 private:
  struct InFlight {
    can::CanFrame frame;
    std::int64_t handed_ns = 0;
    std::uint64_t seq = 0;  ///< order of handing over
  };
  void pump() noexcept;
  std::size_t limit() const noexcept;  ///< unconfirmed frames at most (window_ > 0)
  /// It beats no unconfirmed frame: behind them in the controller's FIFO it keeps the order.
  bool fits_behind_unconfirmed(const can::CanFrame& frame) const noexcept;
  void release(std::size_t count) noexcept;  ///< the oldest `count` unconfirmed frames
  void remove(std::size_t index) noexcept;
  /// A waiting frame beats an unconfirmed one: withdraw those from the bus (once at a time).
  void abort_if_inverted(std::int64_t now_ns) noexcept;
  void request_abort(std::int64_t now_ns) noexcept;

  can::Bus& bus_;
  std::size_t window_;
  TxQueue queue_;
  std::array<InFlight, kMaxWindow> in_flight_{};  ///< oldest first
  std::size_t in_flight_count_ = 0;
  bool abort_supported_;
  bool abort_requested_ = false;  ///< until the unconfirmed frames are resolved
  std::int64_t abort_requested_ns_ = 0;
  std::uint64_t abort_seq_ = 0;  ///< frames handed over before the request have seq below it
  std::uint64_t next_seq_ = 0;
  TransmitterCounters counters_;
};

}  // namespace zenith::ctl
