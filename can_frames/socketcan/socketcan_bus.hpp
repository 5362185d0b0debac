// The SocketCAN backend (`socketcan:IFACE`): a raw CAN socket bound to one interface, for real
// hardware or vcan, in real time on CLOCK_MONOTONIC.
//
// - Non-blocking socket; receive() waits in ppoll() until the deadline (ns resolution, resumed
//   after signals with the remaining time recomputed), never returning kTimeout early.
// - Filters are the kernel's (CAN_RAW_FILTER): frames that don't match never reach us.
//   CanFilter compares id bits only, so a standard filter for 0x185 also passes the extended
//   id 0x00000185 (the kernel mask leaves out CAN_EFF_FLAG/CAN_RTR_FLAG).
// - Receive timestamps are the kernel's software timestamps (CLOCK_REALTIME), converted to
//   CLOCK_MONOTONIC (realtime_to_monotonic.hpp gives the approach and its error), then clamped
//   to [previous frame's time, now] so that they never decrease nor lie in the future.
//   Without kernel timestamps (not expected on Linux ≥ 2.6.30) the time of recvmsg is used.
// - Frames the kernel drops because our receive buffer is full are counted through
//   SO_RXQ_OVFL into BusStats::rx_overruns. The kernel reports the drop count with the next
//   frame it does queue, so drops show up when a later frame is received.
// - Error frames (CAN_RAW_ERR_FILTER, all classes) arrive with kFlagError, id = error class
//   (linux/can/error.h), data = details; counted in error_frames, not rx_frames.
// - send() refuses (kInvalidFrame) frames that fail is_valid() and error frames: a real
//   controller's driver would put an error frame's class on the wire as a data frame id.
//
// Thread safety: one thread may send while another receives; set_filters, receive and
// destruction must not overlap each other. send() and receive() never allocate.
#pragma once

#include <sys/socket.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "can_frames/bus/bus.hpp"
#include "can_frames/bus/real_time_clock.hpp"
#include "can_frames/socketcan/realtime_to_monotonic.hpp"

namespace zenith::can {

class SocketCanBus final : public Bus {
 public:
  /// Opens a raw CAN socket on `iface` (e.g. "vcan0", "can0"). Throws BusError naming
  /// "socketcan:IFACE" and the cause: no CAN in the kernel, no such interface, not a CAN
  /// interface, interface down, or a failing socket option. `filters` (empty: receive all;
  /// up to kMaxFilters) are applied before the socket is bound, so that no other frame is
  /// ever queued; set_filters() later cannot take back frames already queued.
  SocketCanBus(std::string_view iface, const BusOptions& options,
               std::span<const CanFilter> filters = {});
  ~SocketCanBus() override;

  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  BusStatus send(const CanFrame& frame) noexcept override;
  BusStatus receive(TimedFrame& out, std::int64_t deadline_ns) noexcept override;
  BusStatus set_filters(std::span<const CanFilter> filters) noexcept override;
  BusStats stats() const noexcept override;
  Clock& clock() noexcept override { return clock_; }
  const std::string& uri() const noexcept override { return uri_; }

  /// The socket, for diagnostics and tests (getsockopt, SO_RCVBUF). The bus keeps ownership.
  int native_handle() const noexcept { return fd_; }
  /// True when the kernel stamps received frames (SO_TIMESTAMPING or SO_TIMESTAMPNS accepted).
  bool kernel_timestamps() const noexcept { return timestamp_option_ != TimestampOption::kNone; }

 private:
  enum class TimestampOption : std::uint8_t { kNone, kTimestamping, kTimestampNs };
  enum class ReadResult : std::uint8_t { kFrame, kWouldBlock, kClosed, kError };

  ReadResult read_one(TimedFrame& out) noexcept;
  std::int64_t receive_time_ns(const msghdr& msg) noexcept;

  int fd_ = -1;
  std::string uri_;
  RealTimeClock clock_;
  TimestampOption timestamp_option_ = TimestampOption::kNone;
  RealtimeToMonotonic realtime_to_monotonic_;
  std::int64_t last_rx_t_ns_ = 0;
  std::uint32_t last_drop_count_ = 0;  ///< the kernel's cumulative SO_RXQ_OVFL count
  alignas(cmsghdr) std::array<unsigned char, 256> control_{};

  std::atomic<std::uint64_t> tx_frames_{0};
  std::atomic<std::uint64_t> rx_frames_{0};
  std::atomic<std::uint64_t> tx_dropped_{0};
  std::atomic<std::uint64_t> rx_overruns_{0};
  std::atomic<std::uint64_t> error_frames_{0};
  std::atomic<std::uint64_t> io_errors_{0};
};

/// Opens `socketcan:IFACE` (IFACE without the scheme). Throws BusError, e.g.
///   socketcan:vcan0: this kernel has no CAN support (socket(AF_CAN) failed: Address family not
///   supported by protocol); use the built-in bus (sim:PATH) or run under tools/vcan-vm
///   socketcan:can7: no such interface
/// Without CAN in the kernel that is the message whatever the interface: it is the cause to fix.
std::unique_ptr<Bus> open_socketcan(std::string_view iface, const BusOptions& options = {});

}  // namespace zenith::can
