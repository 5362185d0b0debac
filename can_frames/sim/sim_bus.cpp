#include "can_frames/sim/sim_bus.hpp"

#include "can_frames/bus/real_time_clock.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <fmt/format.h>
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>

namespace zenith::can::sim {
namespace {

// ppoll() timeout until an absolute CLOCK_MONOTONIC deadline.
timespec timeout_until(std::int64_t deadline_ns) noexcept {
  const std::int64_t left = std::max<std::int64_t>(0, deadline_ns - monotonic_now_ns());
  return {static_cast<time_t>(left / 1'000'000'000), static_cast<long>(left % 1'000'000'000)};
}

}  // namespace

int connect_to_daemon(const std::string& path, const WireMessage& hello, WireMessage& welcome) {
  sockaddr_un addr{};
  if (path.empty() || path.size() >= sizeof(addr.sun_path)) {
    throw BusError(fmt::format("sim:{}: socket path must be 1..{} characters", path,
                               sizeof(addr.sun_path) - 1));
  }
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, path.c_str(), sizeof(addr.sun_path) - 1);
  const int fd = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
  if (fd < 0) throw BusError(fmt::format("sim:{}: socket: {}", path, std::strerror(errno)));
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    const int e = errno;
    ::close(fd);
    if (e == ENOENT || e == ECONNREFUSED) {
      throw BusError(
          fmt::format("sim:{}: no built-in bus running there (start one with "
                      "`zenith-canbus --socket {}`)",
                      path, path));
    }
    throw BusError(fmt::format("sim:{}: connect: {}", path, std::strerror(e)));
  }
  if (const int e = send_message(fd, hello, false); e != 0) {
    ::close(fd);
    throw BusError(fmt::format("sim:{}: sending HELLO: {}", path, std::strerror(e)));
  }
  pollfd p{fd, POLLIN, 0};
  if (::poll(&p, 1, 10'000) <= 0) {
    ::close(fd);
    throw BusError(fmt::format("sim:{}: the bus did not answer within 10 s", path));
  }
  const int e = receive_message(fd, welcome, false);
  if (e != 0 || welcome.type != MsgType::kWelcome) {
    ::close(fd);
    const std::string why =
        e != 0 ? std::strerror(e)
               : std::string(welcome.name, strnlen(welcome.name, sizeof(welcome.name)));
    throw BusError(fmt::format("sim:{}: the bus refused the connection: {}", path, why));
  }
  return fd;
}

SimBus::SimBus(const std::string& socket_path, const BusOptions& options, bool observer)
    : uri_("sim:" + socket_path) {
  WireMessage hello;
  hello.type = MsgType::kHello;
  hello.arg = kProtocolVersion;
  hello.flags = static_cast<std::uint8_t>((options.receive_own_frames ? kHelloReceiveOwn : 0) |
                                          (options.receive_error_frames ? kHelloReceiveErrors : 0) |
                                          (observer ? kHelloObserver : 0));
  std::snprintf(hello.name, sizeof(hello.name), "%s", options.client_name.c_str());
  if (options.filters.size() > kMaxFilters) {
    throw BusError(fmt::format("sim:{}: {} filters, at most {}", socket_path,
                               options.filters.size(), kMaxFilters));
  }
  hello.n = static_cast<std::uint16_t>(options.filters.size());
  std::copy(options.filters.begin(), options.filters.end(), hello.filters);
  WireMessage welcome;
  fd_ = connect_to_daemon(socket_path, hello, welcome);
  // An observer keeps a real-time clock even on a virtual-time bus: it never blocks the
  // daemon, it just reads frames (with their virtual timestamps) as they come.
  virtual_ = welcome.arg == 1 && !observer;
  virtual_now_ns_ = welcome.t_ns;
}

SimBus::~SimBus() {
  if (fd_ >= 0) {
    flush_sends();  // frames sent just before leaving still go out
    ::close(fd_);
  }
}

bool SimBus::queue_push(const TimedFrame& f) noexcept {
  if (queue_size_ == kQueueCapacity) {
    ++stats_.rx_overruns;
    return false;
  }
  queue_[(queue_head_ + queue_size_) % kQueueCapacity] = f;
  ++queue_size_;
  return true;
}

bool SimBus::queue_pop(TimedFrame& f) noexcept {
  if (queue_size_ == 0) return false;
  f = queue_[queue_head_];
  queue_head_ = (queue_head_ + 1) % kQueueCapacity;
  --queue_size_;
  return true;
}

void SimBus::note_frame(const WireMessage& m) noexcept {
  ++stats_.rx_frames;
  if (m.frame.flags & kFlagError) ++stats_.error_frames;
  if (virtual_) virtual_now_ns_ = std::max(virtual_now_ns_, m.t_ns);
}

BusStatus SimBus::read_message(WireMessage& m, bool nonblocking) noexcept {
  const int e = receive_message(fd_, m, nonblocking);
  if (e == 0) {
    if (m.type == MsgType::kError) {
      closed_ = true;
      return BusStatus::kClosed;
    }
    return BusStatus::kOk;
  }
  if (e == EAGAIN || e == EWOULDBLOCK) return BusStatus::kTimeout;
  closed_ = true;
  if (e != ECONNRESET) ++stats_.io_errors;
  return BusStatus::kClosed;
}

BusStatus SimBus::send(const CanFrame& frame) noexcept {
  if (!is_valid(frame)) return BusStatus::kInvalidFrame;
  if (closed_) return BusStatus::kClosed;
  if (virtual_) {
    if (sends_count_ == kSendBatch && flush_sends() != BusStatus::kOk) return BusStatus::kClosed;
    WireMessage& m = sends_[sends_count_++];
    m.type = MsgType::kSend;
    m.frame = frame;
    ++stats_.tx_frames;
    return BusStatus::kOk;
  }
  WireMessage m;
  m.type = MsgType::kSend;
  m.frame = frame;
  const int e = send_message(fd_, m, true);
  if (e == 0) {
    ++stats_.tx_frames;
    return BusStatus::kOk;
  }
  if (e == EAGAIN || e == EWOULDBLOCK) {
    ++stats_.tx_dropped;
    return BusStatus::kBufferFull;
  }
  ++stats_.io_errors;
  closed_ = true;
  return BusStatus::kClosed;
}

BusStatus SimBus::flush_sends() noexcept {
  if (sends_count_ == 0) return BusStatus::kOk;
  const WireMessage* batch[kSendBatch + 1];
  for (std::size_t i = 0; i < sends_count_; ++i) batch[i] = &sends_[i];
  std::size_t sent = 0;
  const int e = send_messages(fd_, batch, sends_count_, false, sent);
  sends_count_ = 0;
  if (e != 0) {
    ++stats_.io_errors;
    closed_ = true;
    return BusStatus::kClosed;
  }
  return BusStatus::kOk;
}

BusStatus SimBus::block_until(std::int64_t t_ns, bool frame_wakes) noexcept {
  WireMessage& block = sends_[sends_count_++];  // there is always room for the BLOCK
  block = WireMessage{};
  block.type = MsgType::kBlock;
  block.t_ns = t_ns;
  block.arg = frame_wakes ? 1 : 0;
  if (flush_sends() != BusStatus::kOk) return BusStatus::kClosed;
  for (;;) {
    std::size_t n = 0;
    const int e = receive_messages(fd_, inbox_.data(), inbox_.size(), false, n);
    if (e != 0) {
      closed_ = true;
      if (e != ECONNRESET) ++stats_.io_errors;
      return BusStatus::kClosed;
    }
    // The protocol puts the wake-up last: everything before it is a frame for the queue.
    for (std::size_t i = 0; i < n; ++i) {
      const WireMessage& m = inbox_[i];
      if (m.type == MsgType::kError) {
        closed_ = true;
        return BusStatus::kClosed;
      }
      if (m.type == MsgType::kWake) {
        virtual_now_ns_ = std::max(virtual_now_ns_, m.t_ns);
        return BusStatus::kTimeout;
      }
      if (m.type != MsgType::kFrame) continue;
      note_frame(m);
      stats_.rx_overruns =
          std::max<std::uint64_t>(stats_.rx_overruns, static_cast<std::uint64_t>(m.arg));
      queue_push({m.frame, m.t_ns});
      if (frame_wakes && (m.flags & 1)) return BusStatus::kOk;
    }
  }
}

BusStatus SimBus::receive(TimedFrame& out, std::int64_t deadline_ns) noexcept {
  if (queue_pop(out)) return BusStatus::kOk;
  if (closed_) return BusStatus::kClosed;
  if (virtual_) {
    if (deadline_ns <= virtual_now_ns_) return BusStatus::kTimeout;
    const BusStatus s = block_until(deadline_ns, true);
    if (s == BusStatus::kClosed) return s;
    // Woken by a frame, or at the deadline with frames that did not wake us: oldest first.
    return queue_pop(out) ? BusStatus::kOk : BusStatus::kTimeout;
  }
  WireMessage m;
  for (;;) {
    pollfd p{fd_, POLLIN, 0};
    const timespec timeout = timeout_until(deadline_ns);
    const int r = ::ppoll(&p, 1, &timeout, nullptr);
    if (r < 0 && errno != EINTR) {
      ++stats_.io_errors;
      return BusStatus::kError;
    }
    if (r > 0) {
      const BusStatus s = read_message(m, true);
      if (s == BusStatus::kClosed) return s;
      if (s == BusStatus::kOk && m.type == MsgType::kFrame) {
        note_frame(m);
        out = {m.frame, m.t_ns};
        return BusStatus::kOk;
      }
    }
    if (monotonic_now_ns() >= deadline_ns) return BusStatus::kTimeout;
  }
}

BusStatus SimBus::set_filters(std::span<const CanFilter> filters) noexcept {
  if (filters.size() > kMaxFilters) return BusStatus::kInvalidFrame;
  if (closed_) return BusStatus::kClosed;
  if (flush_sends() != BusStatus::kOk) return BusStatus::kClosed;  // keep the order
  WireMessage m;
  m.type = MsgType::kFilters;
  m.n = static_cast<std::uint16_t>(filters.size());
  std::copy(filters.begin(), filters.end(), m.filters);
  if (send_message(fd_, m, false) != 0) {
    ++stats_.io_errors;
    return BusStatus::kError;
  }
  return BusStatus::kOk;
}

BusStatus SimBus::set_wake_filters(std::span<const CanFilter> filters) noexcept {
  if (filters.size() > kMaxFilters) return BusStatus::kInvalidFrame;
  if (closed_) return BusStatus::kClosed;
  if (!virtual_) return BusStatus::kOk;
  if (flush_sends() != BusStatus::kOk) return BusStatus::kClosed;
  WireMessage m;
  m.type = MsgType::kWakeFilters;
  m.n = static_cast<std::uint16_t>(filters.size());
  std::copy(filters.begin(), filters.end(), m.filters);
  return send_message(fd_, m, false) == 0 ? BusStatus::kOk : BusStatus::kClosed;
}

std::int64_t SimBus::SimClock::now_ns() noexcept {
  return bus_.virtual_ ? bus_.virtual_now_ns_ : monotonic_now_ns();
}

BusStatus SimBus::SimClock::sleep_until(std::int64_t t_ns) noexcept {
  if (!bus_.virtual_) {
    RealTimeClock real;
    return real.sleep_until(t_ns);
  }
  if (t_ns <= bus_.virtual_now_ns_) return BusStatus::kOk;
  if (bus_.closed_) return BusStatus::kClosed;
  const BusStatus s = bus_.block_until(t_ns, false);
  return s == BusStatus::kTimeout ? BusStatus::kOk : s;
}

SimBusControl::SimBusControl(const std::string& socket_path) : path_(socket_path) {
  WireMessage hello;
  hello.type = MsgType::kHello;
  hello.arg = kProtocolVersion;
  hello.flags = kHelloControl;
  std::snprintf(hello.name, sizeof(hello.name), "control");
  WireMessage welcome;
  fd_ = connect_to_daemon(socket_path, hello, welcome);
}

SimBusControl::~SimBusControl() {
  if (fd_ >= 0) ::close(fd_);
}

void SimBusControl::send(const WireMessage& m) {
  if (const int e = send_message(fd_, m, false); e != 0) {
    throw BusError(fmt::format("sim:{}: control: {}", path_, std::strerror(e)));
  }
}

void SimBusControl::start(int expected_participants) {
  WireMessage m;
  m.type = MsgType::kStart;
  m.arg = expected_participants;
  send(m);
}

void SimBusControl::add_fault(const FaultRule& rule) {
  WireMessage m;
  m.type = MsgType::kFaultAdd;
  m.fault = rule;
  send(m);
}

void SimBusControl::clear_faults() {
  WireMessage m;
  m.type = MsgType::kFaultClear;
  send(m);
}

void SimBusControl::shutdown() {
  WireMessage m;
  m.type = MsgType::kShutdown;
  send(m);
}

SimBusStatistics SimBusControl::statistics() {
  WireMessage req;
  req.type = MsgType::kStatsRequest;
  send(req);
  SimBusStatistics out;
  for (;;) {
    WireMessage m;
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 10'000) <= 0)
      throw BusError(fmt::format("sim:{}: no statistics within 10 s", path_));
    if (const int e = receive_message(fd_, m, false); e != 0) {
      throw BusError(fmt::format("sim:{}: statistics: {}", path_, std::strerror(e)));
    }
    if (m.type == MsgType::kStatsEnd) {
      out.now_ns = m.t_ns;
      return out;
    }
    if (m.type != MsgType::kStats) continue;
    const StatsRecord& r = m.stats;
    if (r.kind == 0) out.ids.push_back({r.id, r.frames, r.bits, r.dropped});
    if (r.kind == 1) {
      out.clients.push_back({std::string(r.name, strnlen(r.name, sizeof(r.name))), r.frames, r.bits,
                             r.dropped, r.overruns});
    }
    if (r.kind == 2) {
      out.busy_ns = r.busy_ns;
      out.elapsed_ns = r.elapsed_ns;
      out.dropped = r.dropped;
    }
  }
}

}  // namespace zenith::can::sim
