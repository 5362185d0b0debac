// One bus API, two backends: SocketCAN (`socketcan:IFACE`, real time) and the built-in bus
// (`sim:PATH`, real or virtual time). Processes do all their waiting through the bus and its
// clock, so that the same code runs in real time and in lockstep virtual time.
//
// The per-frame calls (send, receive, clock) never throw and never allocate; they return a
// BusStatus. Opening a bus may throw BusError with a message naming the URI and the cause.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "can_frames/bus/can_frame.hpp"

namespace zenith::can {

enum class BusStatus : std::uint8_t {
  kOk,
  kTimeout,       ///< the deadline passed without a frame
  kClosed,        ///< the bus went away (daemon ended, interface down)
  kInvalidFrame,  ///< send: the frame fails is_valid()
  kBufferFull,    ///< send: the transmit queue is full; the frame was not sent (counted)
  kError,         ///< an operating-system error (counted in BusStats::io_errors)
};

const char* to_string(BusStatus status) noexcept;

/// Matches when (frame.id & mask) == (id & mask); like SocketCAN's can_filter. Error frames are
/// delivered only with receive_error_frames set in BusOptions.
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;  ///< 0 matches everything
};

struct BusStats {
  std::uint64_t tx_frames = 0;
  std::uint64_t rx_frames = 0;
  std::uint64_t tx_dropped = 0;    ///< send refused (buffer full)
  std::uint64_t rx_overruns = 0;   ///< frames lost before we read them (kernel or daemon count)
  std::uint64_t error_frames = 0;  ///< error frames received
  std::uint64_t io_errors = 0;
};

/// The bus clock. Real time: CLOCK_MONOTONIC. Virtual time: the built-in bus's clock, which
/// advances only when every participant is blocked in sleep_until or receive.
class Clock {
 public:
  virtual ~Clock() = default;
  virtual std::int64_t now_ns() noexcept = 0;
  /// Blocks until the clock reaches t_ns (returns at once if it has). kClosed if the bus ended.
  virtual BusStatus sleep_until(std::int64_t t_ns) noexcept = 0;
};

struct BusOptions {
  std::string client_name = "zenith";  ///< shown in the built-in bus's statistics and logs
  bool receive_own_frames = false;  ///< echo our own sent frames back (like CAN_RAW_RECV_OWN_MSGS)
  bool receive_error_frames = false;
  /// Built-in bus only: a monitor that receives every frame, cannot send and never holds back
  /// virtual time (its clock is then real time; frames keep their bus timestamps).
  bool observer = false;
  /// Receive filters applied before the first frame can arrive (set_filters later may let a
  /// few unfiltered frames in first). Up to kMaxFilters.
  std::vector<CanFilter> filters;
};

class Bus {
 public:
  virtual ~Bus() = default;

  /// Queues a frame for transmission. Never blocks.
  virtual BusStatus send(const CanFrame& frame) noexcept = 0;

  /// Waits for the next frame until deadline_ns on the bus clock. kTimeout when it passes.
  virtual BusStatus receive(TimedFrame& out, std::int64_t deadline_ns) noexcept = 0;

  /// Withdraws every frame this node handed over that has not started on the bus, as a CAN
  /// controller's transmit abort request does: each comes back through receive() as an own
  /// frame with TimedFrame::aborted set, in the order sent (a frame already on the wire goes on
  /// and echoes as usual). Never blocks. False when the backend cannot withdraw frames
  /// (SocketCAN has no abort: the kernel and the controller send what they were given).
  virtual bool abort_pending() noexcept { return false; }
  /// Whether abort_pending can withdraw anything here (the built-in bus: yes; SocketCAN: no).
  virtual bool can_abort() const noexcept { return false; }

  /// Replaces the receive filters; an empty list receives everything. Up to kMaxFilters.
  virtual BusStatus set_filters(std::span<const CanFilter> filters) noexcept = 0;

  virtual BusStats stats() const noexcept = 0;
  virtual Clock& clock() noexcept = 0;
  virtual const std::string& uri() const noexcept = 0;
};

inline constexpr std::size_t kMaxFilters = 32;

/// Thrown by open_bus and backend constructors only.
class BusError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Opens `socketcan:IFACE` or `sim:PATH`. Throws BusError naming the URI and what went wrong
/// (unknown scheme, no such interface, kernel without CAN support, no daemon at PATH, ...).
std::unique_ptr<Bus> open_bus(std::string_view uri, const BusOptions& options = {});

}  // namespace zenith::can
