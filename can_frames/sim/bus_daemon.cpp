// The daemon's connections and transport: the Unix socket (joins, hang-ups, control), the
// shared-memory channels of participants and observers, and the loop that waits on the bell.
#include "can_frames/sim/bus_daemon.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <fmt/format.h>
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <limits>
#include <new>
#include <optional>

#include "can_frames/bus/real_time_clock.hpp"
#include "can_frames/sim/bus_daemon_client.hpp"

namespace zenith::can::sim {
namespace {

constexpr std::int64_t kMaxWaitTuningNs = 10'000'000;
// Real time: a client's transmit queue in the daemon, like a controller's FIFO. Beyond it,
// its sends stay in its ring, which then fills and refuses frames (counted by the client).
constexpr std::size_t kRealTimeTxQueueLimit = 1024;
// The sockets are looked at this often while the bus is busy, backing off to the maximum
// when idle. That bounds how long a join or a dead client's hang-up waits to be noticed.
constexpr std::int64_t kPollMinNs = 1'000'000, kPollMaxNs = 8'000'000;

std::size_t usable_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof(set), &set) != 0) return 1;
  return static_cast<std::size_t>(CPU_COUNT(&set));
}

std::string errno_text(int e) { return std::strerror(e); }

// The socket's directory must be private: other users must not reach the bus.
void prepare_private_directory(const std::string& socket_path) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(socket_path).parent_path().empty()
                           ? fs::path(".")
                           : fs::path(socket_path).parent_path();
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0) {
    if (::mkdir(dir.c_str(), 0700) != 0) {
      throw BusError(fmt::format("zenith-canbus: cannot create socket directory {}: {}",
                                 dir.string(), errno_text(errno)));
    }
    return;
  }
  if (!S_ISDIR(st.st_mode)) {
    throw BusError(fmt::format("zenith-canbus: {} is not a directory", dir.string()));
  }
  if ((st.st_mode & 077) != 0 || st.st_uid != ::geteuid()) {
    throw BusError(fmt::format(
        "zenith-canbus: socket directory {} must be private (owned by you, mode 0700; it is {:o}); "
        "use a directory of its own, e.g. $(mktemp -d)/bus.sock",
        dir.string(), st.st_mode & 0777));
  }
}

}  // namespace

BusDaemon::BusDaemon(DaemonOptions options) : options_(std::move(options)) {
  if (options_.bitrate_bps < 10'000 || options_.bitrate_bps > 1'000'000) {
    throw BusError(fmt::format("zenith-canbus: --bitrate {}: expected 10000..1000000 bit/s",
                               options_.bitrate_bps));
  }
  if (options_.spin_ns == DaemonOptions::kModeDefaultSpin) {
    options_.spin_ns =
        options_.virtual_time ? DaemonOptions::kVirtualTimeSpinNs : DaemonOptions::kRealTimeSpinNs;
  }
  if (options_.spin_ns < 0 || options_.spin_ns > kMaxWaitTuningNs || options_.timer_lead_ns < 0 ||
      options_.timer_lead_ns > kMaxWaitTuningNs) {
    throw BusError("zenith-canbus: --spin-us and --timer-lead-us: expected 0..10000");
  }
  constexpr std::size_t kPathBytes = sizeof(sockaddr_un::sun_path);
  if (options_.socket_path.empty() || options_.socket_path.size() >= kPathBytes) {
    throw BusError(fmt::format("zenith-canbus: socket path '{}' must be 1..{} characters",
                               options_.socket_path, kPathBytes - 1));
  }
  if (options_.listen_fd >= 0) {
    adopt_listening_socket();
  } else {
    listen_on_socket();
  }
  bell_memory_ = SharedMemory::create("zenith-canbus-bell", 4096);
  bell_page_ = new (bell_memory_.data()) BellPage;
  started_ = !options_.virtual_time;
  start_ns_ = options_.virtual_time ? 0 : real_now_ns();
  bus_ = RealTimeBus(options_.bitrate_bps, start_ns_);
  poll_interval_ns_ = kPollMinNs;
  // On one CPU a spinner only delays the one it waits for.
  if (usable_cpus() < 2) options_.spin_ns = 0;
  if (options_.virtual_time) {
    // Not populated: its 11 MiB are mostly receive and transmit rings of slots nobody takes,
    // and in virtual time a page fault costs throughput only. Populating it cost the daemon
    // and every client about 6 ms at start.
    timeline_memory_ =
        SharedMemory::create("zenith-canbus-timeline", SharedTimeline::bytes(), false);
    timeline_ =
        SharedTimeline::create(timeline_memory_.data(), options_.bitrate_bps, options_.spin_ns);
  }
}

void BusDaemon::listen_on_socket() {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, options_.socket_path.c_str(), sizeof(addr.sun_path) - 1);
  prepare_private_directory(options_.socket_path);
  // A socket file left by a dead daemon is removed; a live daemon is an error.
  {
    const int probe = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
    if (probe >= 0 && ::connect(probe, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0) {
      ::close(probe);
      throw BusError(
          fmt::format("zenith-canbus: a bus is already running at {}", options_.socket_path));
    }
    if (probe >= 0) ::close(probe);
    ::unlink(options_.socket_path.c_str());
  }
  listen_fd_ = listen_on_socket_path(options_.socket_path, true);
  if (listen_fd_ < 0) {
    throw BusError(fmt::format("zenith-canbus: cannot listen on {}: {}", options_.socket_path,
                               errno_text(errno)));
  }
}

void BusDaemon::adopt_listening_socket() {
  const int fd = options_.listen_fd;
  const auto refuse = [&](const std::string& what) {
    throw BusError(fmt::format("zenith-canbus: --listen-fd {}: {}", fd, what));
  };
  int type = 0, accepting = 0;
  socklen_t len = sizeof(type);
  if (::getsockopt(fd, SOL_SOCKET, SO_TYPE, &type, &len) != 0) refuse(errno_text(errno));
  len = sizeof(accepting);
  if (::getsockopt(fd, SOL_SOCKET, SO_ACCEPTCONN, &accepting, &len) != 0) {
    refuse(errno_text(errno));
  }
  sockaddr_un bound{};
  len = sizeof(bound);
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &len) != 0) refuse(errno_text(errno));
  if (bound.sun_family != AF_UNIX || type != SOCK_SEQPACKET || accepting == 0) {
    refuse("not a listening Unix SOCK_SEQPACKET socket");
  }
  const std::string path(bound.sun_path, ::strnlen(bound.sun_path, sizeof(bound.sun_path)));
  if (path != options_.socket_path) {
    refuse(fmt::format("bound to '{}', not to --socket {}", path, options_.socket_path));
  }
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) != 0 ||
      ::fcntl(fd, F_SETFD, FD_CLOEXEC) != 0) {
    refuse(errno_text(errno));
  }
  listen_fd_ = fd;
}

BusDaemon::~BusDaemon() {
  if (timeline_.valid()) {
    // Participants waiting in their slots learn at once that the bus is gone.
    timeline_.header().closed.store(1, std::memory_order_seq_cst);
    for (std::uint32_t i = 0; i < kMaxSlots; ++i)
      ring(timeline_.slot(i).bell, &timeline_.header().waking);
  }
  for (auto& [id, c] : clients_) {
    // Clients waiting on their bell learn at once that the bus is gone.
    if (c->has_channel()) {
      c->channel.header->closed.store(1, std::memory_order_seq_cst);
      ring_client(*c);
    }
    ::close(c->fd);
  }
  if (listen_fd_ >= 0) {
    ::close(listen_fd_);
    ::unlink(options_.socket_path.c_str());
  }
}

void BusDaemon::request_stop() noexcept {
  stop_.store(true);
  if (bell_page_) ring(bell_page_->bell, &bell_page_->waking);
}

std::int64_t BusDaemon::real_now_ns() const noexcept { return monotonic_now_ns(); }

std::int64_t BusDaemon::now_ns() const noexcept {
  return options_.virtual_time ? timeline_.header().now_ns.load(std::memory_order_acquire)
                               : real_now_ns();
}

void BusDaemon::log(const std::string& text) const {
  if (options_.verbose) std::fprintf(stderr, "zenith-canbus: %s\n", text.c_str());
}

void BusDaemon::accept_client() {
  for (;;) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
    if (fd < 0) return;
    auto c = std::make_unique<Client>();
    c->fd = fd;
    c->id = next_client_id_++;
    if (timeline_.valid()) {
      std::optional<TimelineLock> lock;
      lock_timeline(lock);
      ++timeline_.header().joining;
      c->joining = true;
    }
    clients_.emplace(c->id, std::move(c));
  }
}

void BusDaemon::welcome(Client& c) {
  WireMessage w;
  w.type = MsgType::kWelcome;
  w.t_ns = now_ns();
  w.arg = options_.virtual_time ? 1 : 0;
  w.flags = started_ ? 1 : 0;
  int fds[2] = {bell_memory_.fd(), -1};
  std::size_t count = 1;
  if (timeline_.valid()) {
    // Virtual time: the timeline instead of a channel, for control connections too (they
    // start time and add faults there, in step with the participants).
    fds[1] = timeline_memory_.fd();
    count = 2;
    w.reserved = c.slot;  // kNoSlot for a control connection
    w.arg |= static_cast<std::int64_t>(c.id) << 32;
    if (const int e = send_message_with_fds(c.fd, w, fds, count); e != 0) {
      c.to_drop = true;
      c.drop_reason = "could not be welcomed";
      any_to_drop_ = true;
    }
    return;
  }
  if (!(c.flags & kHelloControl)) {
    try {
      c.channel_memory = SharedMemory::create("zenith-canbus-channel", channel_bytes());
    } catch (const BusError& e) {
      std::fprintf(stderr, "%s (client '%s')\n", e.what(), c.name.c_str());
      WireMessage err;
      err.type = MsgType::kError;
      std::snprintf(err.name, sizeof(err.name), "the bus has no shared memory");
      send_message(c.fd, err, true);
      c.to_drop = true;
      c.drop_reason = "no shared memory";
      any_to_drop_ = true;
      return;
    }
    fds[1] = c.channel_memory.fd();
    count = 2;
  }
  const ChannelEnd end =
      c.channel_memory.data()
          ? init_channel_as_daemon(c.channel_memory, options_.spin_ns, options_.timer_lead_ns)
          : ChannelEnd{};
  if (const int e = send_message_with_fds(c.fd, w, fds, count); e != 0) {
    c.to_drop = true;
    c.drop_reason = "could not be welcomed";
    any_to_drop_ = true;
    return;
  }
  c.channel_memory.close_fd();  // the client has its own; the mapping stays
  c.channel = end;              // from now on its messages go through the rings
}

void BusDaemon::drop_client(std::uint32_t id, const char* why) {
  auto it = clients_.find(id);
  if (it == clients_.end()) return;
  Client& c = *it->second;
  if (timeline_.valid()) timeline_left(c);
  if (c.has_channel()) {
    // What it wrote before leaving or dying still counts: frames it sent still go out.
    c.to_drop = false;
    WireMessage m;
    std::size_t len = 0;
    while (c.channel.in.pop(&m, sizeof(m), len) == RingReader::Pop::kOk && !c.to_drop) {
      if (!is_well_formed(m, len)) break;
      handle_message(c, m);
    }
    c.channel.header->closed.store(1, std::memory_order_seq_cst);
    ring_client(c);
  }
  log(fmt::format("client {} '{}' left ({})", id, c.name, why));
  // Frames it queued are on their way, as with a CAN controller's transmit buffer: they still go.
  bus_.leave(id);
  ::close(c.fd);
  clients_.erase(it);
}

void BusDaemon::drop_marked_clients() {
  if (!any_to_drop_) return;
  any_to_drop_ = false;
  for (auto it = clients_.begin(); it != clients_.end();) {
    const auto next = std::next(it);
    if (it->second->to_drop) drop_client(it->first, it->second->drop_reason);
    it = next;
  }
}

void BusDaemon::send_error(Client& c, const std::string& text) {
  WireMessage err;
  err.type = MsgType::kError;
  std::snprintf(err.name, sizeof(err.name), "%s", text.c_str());
  queue_to(c, err);
}

void BusDaemon::handle_hello(Client& c, const WireMessage& m) {
  if (c.hello_done) return;
  if (m.arg != kProtocolVersion) {
    send_error(c, fmt::format("protocol {}, bus has {}", m.arg % 1000, kProtocolVersion));
    return;
  }
  c.name.assign(m.name, strnlen(m.name, sizeof(m.name)));
  c.flags = m.flags;
  c.filters.assign(m.filters, m.filters + std::min<std::size_t>(m.n, kMaxFilters));
  c.hello_done = true;
  if (timeline_.valid()) {
    timeline_joined(c, m);
    if (c.to_drop) return;
  } else if (c.participant()) {
    bus_.join(c.id, c.name);
  }
  welcome(c);
  log(fmt::format("client {} '{}' joined", c.id, c.name));
}

void BusDaemon::handle_send(Client& c, const WireMessage& m) {
  // (Virtual time: frames go into the client's slot, never through here.)
  if (!c.participant() || !is_valid(m.frame) || options_.virtual_time) {
    ++c.dropped;
    return;
  }
  // The sender's own stamp, within reason: it cannot be in the future, and a frame stamped
  // long ago (a stalled daemon) starts no earlier than a second back.
  const std::int64_t now = real_now_ns();
  bus_.send(c.id, m.frame, std::clamp(m.t_ns, now - 1'000'000'000, now));
  ++c.tx_frames;
}

void BusDaemon::handle_abort(Client& c) {
  // What has not started goes back to its sender, marked: a controller's abort request.
  WireMessage back;
  back.type = MsgType::kFrame;
  back.flags = kFrameOwn | kFrameAborted;
  back.t_ns = real_now_ns();
  for (const CanFrame& f : bus_.abort(c.id)) {
    back.frame = f;
    back.arg = static_cast<std::int64_t>(c.overruns);
    queue_to(c, back);
  }
}

void BusDaemon::handle_fault(Client& c, const WireMessage& m) {
  if (m.type == MsgType::kFaultAdd) {
    if (const std::string why = fault_rule_error(m.fault); !why.empty()) {
      // SimBusControl checks first, so this is a foreign or broken client: refuse the rule.
      std::fprintf(stderr, "zenith-canbus: client '%s': %s: refused\n", c.name.c_str(),
                   why.c_str());
      send_error(c, "fault rule refused (see daemon)");
      return;
    }
  }
  if (!timeline_.valid()) {
    if (m.type == MsgType::kFaultAdd) bus_.add_fault(m.fault);
    if (m.type == MsgType::kFaultClear) bus_.clear_faults();
    return;
  }
  std::optional<TimelineLock> lock;
  lock_timeline(lock);
  if (m.type == MsgType::kFaultClear) {
    timeline_.clear_faults();
  } else if (!timeline_.add_fault(m.fault)) {
    send_error(c, fmt::format("more than {} fault rules", kMaxFaultRules));
  }
}

void BusDaemon::handle_message(Client& c, const WireMessage& m) {
  if (!c.hello_done && m.type != MsgType::kHello) {
    send_error(c, "expected HELLO first");
    return;
  }
  switch (m.type) {
    case MsgType::kHello:
      handle_hello(c, m);
      break;
    case MsgType::kSend:
      handle_send(c, m);
      break;
    case MsgType::kFilters:
      c.filters.assign(m.filters, m.filters + std::min<std::size_t>(m.n, kMaxFilters));
      break;
    case MsgType::kWakeFilters:
    case MsgType::kBlock:
      break;  // virtual time only, and then in the slot
    case MsgType::kAbort:
      handle_abort(c);
      break;
    case MsgType::kBye:
      c.to_drop = true;
      c.drop_reason = "closed";
      any_to_drop_ = true;
      break;
    case MsgType::kStart:
      if (timeline_.valid()) {
        std::optional<TimelineLock> lock;
        lock_timeline(lock);
        timeline_.request_start(m.arg);
        timeline_.advance();
      }
      break;
    case MsgType::kFaultAdd:
    case MsgType::kFaultClear:
      handle_fault(c, m);
      break;
    case MsgType::kStatsRequest:
      if (timeline_.valid()) {
        send_timeline_stats(c);
      } else {
        send_stats(c);
      }
      break;
    case MsgType::kShutdown:
      stop_.store(true);
      break;
    default:
      break;
  }
}

void BusDaemon::service_channel(Client& c) {
  WireMessage m;
  std::size_t len = 0;
  while (!c.to_drop) {
    // Real time: a full transmit queue leaves the rest in the ring (the sender sees it full).
    if (!options_.virtual_time && bus_.queued(c.id) >= kRealTimeTxQueueLimit) return;
    const RingReader::Pop r = c.channel.in.pop(&m, sizeof(m), len);
    if (r == RingReader::Pop::kEmpty) return;
    if (r == RingReader::Pop::kCorrupt || !is_well_formed(m, len)) {
      c.to_drop = true;
      c.drop_reason = "broke the shared-memory protocol";
      any_to_drop_ = true;
      return;
    }
    handle_message(c, m);
  }
}

bool BusDaemon::service_channels() {
  bool any = false;
  for (auto& [id, c] : clients_) {
    if (c->has_channel() && c->channel.in.has_data()) {
      any = true;
      service_channel(*c);
    }
  }
  return any;
}

void BusDaemon::read_socket(Client& c) {
  WireMessage inbox[16];
  for (;;) {
    std::size_t n = 0;
    const int e = receive_messages(c.fd, inbox, std::size(inbox), true, n);
    for (std::size_t k = 0; k < n; ++k) handle_message(c, inbox[k]);
    if (e == EAGAIN || e == EWOULDBLOCK) return;
    if (e != 0) {
      c.to_drop = true;
      c.drop_reason = e == ECONNRESET ? "closed" : "socket error";
      any_to_drop_ = true;
      return;
    }
    if (n < std::size(inbox)) return;
  }
}

bool BusDaemon::poll_sockets() {
  poll_fds_.clear();
  poll_ids_.clear();
  poll_fds_.push_back({listen_fd_, POLLIN, 0});
  for (auto& [id, c] : clients_) {
    const bool out = !c->has_channel() && !c->outbox.empty();
    poll_fds_.push_back({c->fd, static_cast<short>(POLLIN | (out ? POLLOUT : 0)), 0});
    poll_ids_.push_back(id);
  }
  const timespec zero{};
  const int r = ::ppoll(poll_fds_.data(), poll_fds_.size(), &zero, nullptr);
  if (r <= 0) return false;
  if (poll_fds_[0].revents & POLLIN) accept_client();
  for (std::size_t i = 0; i < poll_ids_.size(); ++i) {
    auto it = clients_.find(poll_ids_[i]);
    if (it == clients_.end()) continue;
    const short ev = poll_fds_[i + 1].revents;
    if (ev & POLLOUT) flush(*it->second);
    if (ev & (POLLIN | POLLHUP | POLLERR)) read_socket(*it->second);
  }
  return true;
}

int BusDaemon::run() {
  Doorbell& bell = bell_page_->bell;
  std::int64_t last_activity_ns = real_now_ns();
  next_poll_ns_ = last_activity_ns;
  while (!stop_.load()) {
    // The key first: a ring after it makes the wait below return at once.
    const std::uint32_t key = doorbell_key(bell);
    // Where we are, for the clients' spinners, and whether one of them spins here (then our
    // own spin yields to it).
    const std::int32_t cpu = current_cpu();
    if (bell_page_->daemon_cpu.load(std::memory_order_relaxed) != cpu)
      bell_page_->daemon_cpu.store(cpu, std::memory_order_relaxed);
    const bool shared = std::any_of(clients_.begin(), clients_.end(), [&](const auto& kv) {
      return kv.second->has_channel() &&
             kv.second->channel.header->spinning_cpu.load(std::memory_order_relaxed) == cpu;
    });
    ringer_cpu_.store(shared ? cpu : -1, std::memory_order_relaxed);
    bool active = !timeline_.valid() && service_channels();
    const std::int64_t now = real_now_ns();
    // (A plain load first: the exchange would take the clients' cache line every round.)
    const bool hinted = bell.hint.load(std::memory_order_relaxed) != 0 && bell.hint.exchange(0);
    if (hinted || now >= next_poll_ns_) {
      active |= poll_sockets();
      const bool backlog = std::any_of(clients_.begin(), clients_.end(),
                                       [](const auto& kv) { return !kv.second->outbox.empty(); });
      poll_interval_ns_ = active || backlog || now - last_activity_ns < kPollMaxNs
                              ? kPollMinNs
                              : std::min(kPollMaxNs, 2 * poll_interval_ns_);
      next_poll_ns_ = now + poll_interval_ns_;
      // A client killed between being woken and running leaves the count up for good; a
      // real one is gone within microseconds, so a count that outlives a poll is taken as
      // stale. (If that was wrong, the late settle drives it below zero: reset that too. It
      // only decides whether spinners yield.)
      std::atomic<std::int32_t>& waking_count =
          timeline_.valid() ? timeline_.header().waking : bell_page_->waking;
      const std::int32_t waking = waking_count.load(std::memory_order_relaxed);
      if (waking < 0 || (waking != 0 && waking == waking_at_last_poll_))
        waking_count.store(0, std::memory_order_relaxed);
      waking_at_last_poll_ = waking;
      if (timeline_.valid()) {
        // Observers are rung by the participants when much waits for them; the rest now.
        timeline_.ring_observers();
        if (!logged_start_ && timeline_.header().started != 0) {
          logged_start_ = true;
          log(fmt::format("virtual time started with {} participants",
                          timeline_.participant_count()));
        }
      }
    }
    drop_marked_clients();
    if (!options_.virtual_time) {
      bus_.advance(real_now_ns(), [this](const CanFrame& f, std::uint32_t sender,
                                         std::int64_t end_ns) { deliver(f, sender, end_ns); });
    }
    notify_clients();
    drop_marked_clients();
    if (active) {
      last_activity_ns = now;
      continue;  // look again before sleeping
    }
    // The daemon sleeps at once: a frame reaches its receivers when the daemon starts it, and
    // starts at its sender's stamp, so the daemon's own wake-up hides in the frame's time on
    // the wire. Spinning for the next send only took a CPU from the client that had work (with
    // a spin of 50 µs, the p99 latency was 20-30 µs worse; docs/PERFORMANCE.md).
    SpinPolicy policy;
    policy.waking = &bell_page_->waking;
    policy.ringer_cpu = &ringer_cpu_;
    std::int64_t deadline = next_poll_ns_;
    if (!options_.virtual_time) {
      const std::int64_t t = bus_.next_event_ns(real_now_ns());
      if (t <= deadline) {
        deadline = t;
        policy.lead_ns = options_.timer_lead_ns;
      }
    }
    wait(bell, key, deadline, policy);
  }
  return 0;
}

}  // namespace zenith::can::sim
