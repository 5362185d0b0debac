#include "can_frames/socketcan/socketcan_bus.hpp"

#include <fmt/format.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <linux/errqueue.h>
#include <linux/net_tstamp.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <utility>

namespace zenith::can {
namespace {

constexpr std::int64_t kNsPerSecond = 1'000'000'000;

std::int64_t to_ns(const timespec& ts) noexcept {
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
}

bool is_gone(int error_number) noexcept {
  // Interface down (ENETDOWN), removed (ENODEV), or its driver went away (ENXIO).
  return error_number == ENETDOWN || error_number == ENODEV || error_number == ENXIO;
}

/// Closes the socket if the constructor throws after creating it.
class FdGuard {
 public:
  explicit FdGuard(int fd) noexcept : fd_(fd) {}
  ~FdGuard() {
    if (fd_ >= 0) close(fd_);
  }
  int release() noexcept { return std::exchange(fd_, -1); }

 private:
  int fd_;
};

/// CAN_RAW_FILTER from CanFilters; false with errno set on failure.
bool apply_filters(int fd, std::span<const CanFilter> filters) noexcept {
  std::array<can_filter, kMaxFilters> kernel_filters{};
  std::size_t count = 0;
  for (const CanFilter& f : filters) {
    kernel_filters[count].can_id = f.id & CAN_EFF_MASK;
    kernel_filters[count].can_mask = f.mask & CAN_EFF_MASK;
    ++count;
  }
  if (count == 0) {
    // An empty CAN_RAW_FILTER list would receive nothing; {0, 0} receives everything.
    kernel_filters[0] = can_filter{0, 0};
    count = 1;
  }
  return setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, kernel_filters.data(),
                    static_cast<socklen_t>(count * sizeof(can_filter))) == 0;
}

void set_int_option(int fd, int level, int name, int value, const std::string& uri,
                    const char* what) {
  if (setsockopt(fd, level, name, &value, sizeof value) != 0) {
    throw BusError(fmt::format("{}: setsockopt({}) failed: {}", uri, what, std::strerror(errno)));
  }
}

}  // namespace

SocketCanBus::SocketCanBus(std::string_view iface, const BusOptions& options,
                           std::span<const CanFilter> filters)
    : uri_(fmt::format("socketcan:{}", iface)) {
  if (iface.empty() || iface.size() >= IF_NAMESIZE ||
      iface.find_first_of("/ \t\n:") != std::string_view::npos) {
    throw BusError(
        fmt::format("{}: invalid interface name (1 to {} characters, no '/', ':' or "
                    "blanks)",
                    uri_, IF_NAMESIZE - 1));
  }
  char name[IF_NAMESIZE] = {};
  iface.copy(name, iface.size());

  // The socket first: without CAN in the kernel, that is the cause to report, even when the
  // interface is missing too (vcan cannot be created on such a kernel).
  const int fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int e = errno;
    if (e == EAFNOSUPPORT || e == EPROTONOSUPPORT) {
      throw BusError(
          fmt::format("{}: this kernel has no CAN support (socket(AF_CAN) failed: {}); "
                      "use the built-in bus (sim:PATH) or run under tools/vcan-vm",
                      uri_, std::strerror(e)));
    }
    throw BusError(fmt::format("{}: socket(AF_CAN) failed: {}", uri_, std::strerror(e)));
  }
  FdGuard guard(fd);

  const unsigned ifindex = if_nametoindex(name);
  if (ifindex == 0) {
    const int e = errno;
    if (e == ENODEV || e == ENXIO) {
      const std::string hint =
          iface.starts_with("vcan")
              ? fmt::format(
                    " (create it: sudo ip link add dev {0} type vcan && sudo ip link set "
                    "up {0})",
                    iface)
              : "";
      throw BusError(fmt::format("{}: no such interface{}", uri_, hint));
    }
    throw BusError(fmt::format("{}: cannot look up the interface: {}", uri_, std::strerror(e)));
  }

  // Our own frames reach other sockets on this host (LOOPBACK, the default) and, if asked,
  // this socket too (RECV_OWN_MSGS).
  set_int_option(fd, SOL_CAN_RAW, CAN_RAW_LOOPBACK, 1, uri_, "CAN_RAW_LOOPBACK");
  set_int_option(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, options.receive_own_frames ? 1 : 0, uri_,
                 "CAN_RAW_RECV_OWN_MSGS");
  const can_err_mask_t err_mask = options.receive_error_frames ? CAN_ERR_MASK : 0;
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0) {
    throw BusError(
        fmt::format("{}: setsockopt(CAN_RAW_ERR_FILTER) failed: {}", uri_, std::strerror(errno)));
  }
  if (filters.size() > kMaxFilters) {
    throw BusError(fmt::format("{}: {} filters; at most {}", uri_, filters.size(), kMaxFilters));
  }
  if (!apply_filters(fd, filters)) {
    throw BusError(
        fmt::format("{}: setsockopt(CAN_RAW_FILTER) failed: {}", uri_, std::strerror(errno)));
  }
  set_int_option(fd, SOL_SOCKET, SO_RXQ_OVFL, 1, uri_, "SO_RXQ_OVFL");

  // Software receive timestamps; SO_TIMESTAMPNS where SO_TIMESTAMPING is refused.
  const int timestamping = SOF_TIMESTAMPING_RX_SOFTWARE | SOF_TIMESTAMPING_SOFTWARE;
  if (setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPING, &timestamping, sizeof timestamping) == 0) {
    timestamp_option_ = TimestampOption::kTimestamping;
  } else {
    const int on = 1;
    if (setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) == 0) {
      timestamp_option_ = TimestampOption::kTimestampNs;
    }
  }

  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = static_cast<int>(ifindex);
  if (bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    const int e = errno;
    if (e == ENODEV) throw BusError(fmt::format("{}: not a CAN interface", uri_));
    throw BusError(fmt::format("{}: bind failed: {}", uri_, std::strerror(e)));
  }

  // A down interface would only show as kClosed on the first send: say it now.
  ifreq request{};
  std::memcpy(request.ifr_name, name, sizeof name);
  if (ioctl(fd, SIOCGIFFLAGS, &request) == 0 && (request.ifr_flags & IFF_UP) == 0) {
    throw BusError(fmt::format("{}: interface is down (sudo ip link set up {})", uri_, iface));
  }

  fd_ = guard.release();
  realtime_to_monotonic_.refresh();
}

SocketCanBus::~SocketCanBus() {
  if (fd_ >= 0) close(fd_);
}

BusStatus SocketCanBus::send(const CanFrame& frame) noexcept {
  if (!is_valid(frame) || (frame.flags & kFlagError) != 0) return BusStatus::kInvalidFrame;
  can_frame out{};
  if ((frame.flags & kFlagExtended) != 0) {
    out.can_id = frame.id | CAN_EFF_FLAG;
  } else {
    out.can_id = frame.id;
  }
  out.len = frame.len;
  if ((frame.flags & kFlagRtr) != 0) {
    out.can_id |= CAN_RTR_FLAG;
  } else {
    std::memcpy(out.data, frame.data.data(), frame.len);
  }
  for (;;) {
    const ssize_t n = ::send(fd_, &out, sizeof out, MSG_DONTWAIT);
    if (n == static_cast<ssize_t>(sizeof out)) {
      tx_frames_.fetch_add(1, std::memory_order_relaxed);
      return BusStatus::kOk;
    }
    if (n >= 0) break;  // a short write of a frame: cannot happen on a raw CAN socket
    const int e = errno;
    if (e == EINTR) continue;
    if (e == EAGAIN || e == EWOULDBLOCK || e == ENOBUFS) {
      // The socket's send buffer or the interface's queue is full.
      tx_dropped_.fetch_add(1, std::memory_order_relaxed);
      return BusStatus::kBufferFull;
    }
    if (is_gone(e)) return BusStatus::kClosed;
    break;
  }
  io_errors_.fetch_add(1, std::memory_order_relaxed);
  return BusStatus::kError;
}

BusStatus SocketCanBus::receive(TimedFrame& out, std::int64_t deadline_ns) noexcept {
  for (;;) {
    // Read first: a queued frame is returned even when the deadline has passed.
    switch (read_one(out)) {
      case ReadResult::kFrame:
        return BusStatus::kOk;
      case ReadResult::kClosed:
        return BusStatus::kClosed;
      case ReadResult::kError:
        return BusStatus::kError;
      case ReadResult::kWouldBlock:
        break;
    }
    const std::int64_t remaining_ns = deadline_ns - monotonic_now_ns();
    if (remaining_ns <= 0) return BusStatus::kTimeout;
    timespec timeout{};
    timeout.tv_sec = static_cast<time_t>(remaining_ns / kNsPerSecond);
    timeout.tv_nsec = static_cast<long>(remaining_ns % kNsPerSecond);
    pollfd p{fd_, POLLIN, 0};
    // Relative timeout, so the remaining time is recomputed on every pass: after EINTR, after
    // a wake-up whose frame another thread took, or after the kernel returns slightly early.
    if (ppoll(&p, 1, &timeout, nullptr) < 0 && errno != EINTR) {
      io_errors_.fetch_add(1, std::memory_order_relaxed);
      return BusStatus::kError;
    }
  }
}

SocketCanBus::ReadResult SocketCanBus::read_one(TimedFrame& out) noexcept {
  for (;;) {
    can_frame in{};
    iovec iov{&in, sizeof in};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control_.data();
    msg.msg_controllen = control_.size();
    const ssize_t n = recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n < 0) {
      const int e = errno;
      if (e == EINTR) continue;
      if (e == EAGAIN || e == EWOULDBLOCK) return ReadResult::kWouldBlock;
      if (is_gone(e)) return ReadResult::kClosed;
      io_errors_.fetch_add(1, std::memory_order_relaxed);
      return ReadResult::kError;
    }
    const std::int64_t t_ns = receive_time_ns(msg);  // also takes the drop count: call always
    // A truncated control buffer could hide a drop count; 256 bytes is ample, but say so.
    if ((msg.msg_flags & MSG_CTRUNC) != 0) io_errors_.fetch_add(1, std::memory_order_relaxed);
    if (n != static_cast<ssize_t>(sizeof in)) {
      // Not a classic frame (CAN FD is off, so this is unexpected): count and skip it.
      io_errors_.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    CanFrame& f = out.frame;
    f = CanFrame{};
    if ((in.can_id & CAN_ERR_FLAG) != 0) {
      f.id = in.can_id & CAN_ERR_MASK;
      f.flags = kFlagError;
      error_frames_.fetch_add(1, std::memory_order_relaxed);
    } else {
      if ((in.can_id & CAN_EFF_FLAG) != 0) {
        f.id = in.can_id & CAN_EFF_MASK;
        f.flags = kFlagExtended;
      } else {
        f.id = in.can_id & CAN_SFF_MASK;
      }
      if ((in.can_id & CAN_RTR_FLAG) != 0) f.flags |= kFlagRtr;
      rx_frames_.fetch_add(1, std::memory_order_relaxed);
    }
    f.len = std::min<std::uint8_t>(in.len, CAN_MAX_DLEN);
    if ((f.flags & kFlagRtr) == 0) std::memcpy(f.data.data(), in.data, f.len);
    out.t_ns = t_ns;
    out.own = (msg.msg_flags & MSG_CONFIRM) != 0;  // our frame, echoed (CAN_RAW_RECV_OWN_MSGS)
    return ReadResult::kFrame;
  }
}

std::int64_t SocketCanBus::receive_time_ns(const msghdr& msg) noexcept {
  std::int64_t realtime_ns = -1;
  for (const cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr;
       c = CMSG_NXTHDR(const_cast<msghdr*>(&msg), const_cast<cmsghdr*>(c))) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SO_RXQ_OVFL && c->cmsg_len >= CMSG_LEN(sizeof(std::uint32_t))) {
      std::uint32_t drops = 0;
      std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
      // Cumulative and 32-bit: the unsigned difference is right across a wrap.
      rx_overruns_.fetch_add(drops - last_drop_count_, std::memory_order_relaxed);
      last_drop_count_ = drops;
    } else if (c->cmsg_type == SCM_TIMESTAMPING &&
               c->cmsg_len >= CMSG_LEN(sizeof(scm_timestamping))) {
      scm_timestamping stamps{};
      std::memcpy(&stamps, CMSG_DATA(c), sizeof stamps);
      realtime_ns = to_ns(stamps.ts[0]);  // ts[0]: software; ts[2]: hardware (not asked for)
    } else if (c->cmsg_type == SCM_TIMESTAMPNS && c->cmsg_len >= CMSG_LEN(sizeof(timespec))) {
      timespec stamp{};
      std::memcpy(&stamp, CMSG_DATA(c), sizeof stamp);
      realtime_ns = to_ns(stamp);
    }
  }

  const std::int64_t now_ns = monotonic_now_ns();
  std::int64_t t_ns = now_ns;
  if (realtime_ns > 0) {
    realtime_to_monotonic_.refresh_if_due(now_ns);
    t_ns = std::min(realtime_to_monotonic_.to_monotonic_ns(realtime_ns), now_ns);
  }
  t_ns = std::max(t_ns, last_rx_t_ns_);
  last_rx_t_ns_ = t_ns;
  return t_ns;
}

BusStatus SocketCanBus::set_filters(std::span<const CanFilter> filters) noexcept {
  if (filters.size() > kMaxFilters) return BusStatus::kError;
  if (!apply_filters(fd_, filters)) {
    io_errors_.fetch_add(1, std::memory_order_relaxed);
    return BusStatus::kError;
  }
  return BusStatus::kOk;
}

BusStats SocketCanBus::stats() const noexcept {
  BusStats s;
  s.tx_frames = tx_frames_.load(std::memory_order_relaxed);
  s.rx_frames = rx_frames_.load(std::memory_order_relaxed);
  s.tx_dropped = tx_dropped_.load(std::memory_order_relaxed);
  s.rx_overruns = rx_overruns_.load(std::memory_order_relaxed);
  s.error_frames = error_frames_.load(std::memory_order_relaxed);
  s.io_errors = io_errors_.load(std::memory_order_relaxed);
  return s;
}

std::unique_ptr<Bus> open_socketcan(std::string_view iface, const BusOptions& options) {
  return std::make_unique<SocketCanBus>(iface, options, options.filters);
}

}  // namespace zenith::can
