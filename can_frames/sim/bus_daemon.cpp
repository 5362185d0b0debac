#include "can_frames/sim/bus_daemon.hpp"

#include <fcntl.h>
#include <poll.h>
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

#include "can_frames/sim/frame_timing.hpp"

namespace zenith::can::sim {
namespace {

constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();
// An observer that falls this far behind loses frames (counted) rather than stalling the bus.
constexpr std::size_t kObserverOutboxLimit = 65536;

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

int arbitration_key(const CanFrame& f) noexcept {
  // Lower wins. Standard and extended compare on the 11 base bits; at a tie the standard frame
  // wins (its IDE bit is dominant); then the remaining 18 bits.
  if (f.flags & kFlagExtended) {
    return static_cast<int>(((f.id >> 18) & 0x7FF) << 19 | 1u << 18 | (f.id & 0x3FFFF));
  }
  return static_cast<int>((f.id & 0x7FF) << 19);
}

}  // namespace

struct BusDaemon::Client {
  int fd = -1;
  std::uint32_t id = 0;
  std::string name;
  std::uint8_t flags = 0;
  bool hello_done = false;
  std::vector<CanFilter> filters;
  std::vector<CanFilter> wake_filters;  // empty: every delivered frame wakes a blocked receive
  bool blocked = false;                 // virtual time: waiting in receive or sleep_until
  std::int64_t wake_ns = 0;
  bool wake_on_frame = false;
  std::deque<WireMessage> outbox;
  std::deque<Pending> tx_queue;
  std::uint64_t tx_frames = 0, rx_frames = 0, overruns = 0, dropped = 0;

  bool participant() const { return hello_done && !(flags & (kHelloObserver | kHelloControl)); }
};

BusDaemon::BusDaemon(DaemonOptions options) : options_(std::move(options)) {
  if (options_.bitrate_bps < 10'000 || options_.bitrate_bps > 1'000'000) {
    throw BusError(fmt::format("zenith-canbus: --bitrate {}: expected 10000..1000000 bit/s",
                               options_.bitrate_bps));
  }
  sockaddr_un addr{};
  if (options_.socket_path.empty() || options_.socket_path.size() >= sizeof(addr.sun_path)) {
    throw BusError(fmt::format("zenith-canbus: socket path '{}' must be 1..{} characters",
                               options_.socket_path, sizeof(addr.sun_path) - 1));
  }
  prepare_private_directory(options_.socket_path);
  // A socket file left by a dead daemon is removed; a live daemon is an error.
  {
    const int probe = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
    addr.sun_family = AF_UNIX;
    std::strncpy(addr.sun_path, options_.socket_path.c_str(), sizeof(addr.sun_path) - 1);
    if (probe >= 0 && ::connect(probe, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0) {
      ::close(probe);
      throw BusError(
          fmt::format("zenith-canbus: a bus is already running at {}", options_.socket_path));
    }
    if (probe >= 0) ::close(probe);
    ::unlink(options_.socket_path.c_str());
  }
  listen_fd_ = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (listen_fd_ < 0 || ::bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 ||
      ::listen(listen_fd_, 64) != 0) {
    const int e = errno;
    if (listen_fd_ >= 0) ::close(listen_fd_);
    throw BusError(
        fmt::format("zenith-canbus: cannot listen on {}: {}", options_.socket_path, errno_text(e)));
  }
  ::chmod(options_.socket_path.c_str(), 0600);
  if (::pipe2(wake_pipe_, O_CLOEXEC | O_NONBLOCK) != 0) {
    throw BusError(fmt::format("zenith-canbus: pipe: {}", errno_text(errno)));
  }
  started_ = !options_.virtual_time;
  start_ns_ = options_.virtual_time ? 0 : real_now_ns();
}

BusDaemon::~BusDaemon() {
  for (auto& [id, c] : clients_) ::close(c->fd);
  if (listen_fd_ >= 0) {
    ::close(listen_fd_);
    ::unlink(options_.socket_path.c_str());
  }
  for (int fd : wake_pipe_) {
    if (fd >= 0) ::close(fd);
  }
}

void BusDaemon::request_stop() noexcept {
  stop_.store(true);
  const char byte = 1;
  [[maybe_unused]] const ssize_t r = ::write(wake_pipe_[1], &byte, 1);
}

std::int64_t BusDaemon::real_now_ns() const noexcept {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::int64_t BusDaemon::now_ns() const noexcept {
  return options_.virtual_time ? virtual_now_ns_ : real_now_ns();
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
    clients_.emplace(c->id, std::move(c));
  }
}

void BusDaemon::queue_to(Client& c, const WireMessage& m) {
  // In virtual time a participant's outbox is never cut (determinism); an observer, or anyone in
  // real time, that stops reading loses frames as a kernel socket would, and they are counted.
  const bool may_drop = (c.flags & kHelloObserver) || !options_.virtual_time;
  if (may_drop && m.type == MsgType::kFrame && c.outbox.size() >= kObserverOutboxLimit) {
    ++c.overruns;
    return;
  }
  c.outbox.push_back(m);
  flush(c);
}

void BusDaemon::flush(Client& c) {
  // One sendmmsg per batch: in virtual time a wake-up usually carries several frames with it.
  while (!c.outbox.empty()) {
    const WireMessage* batch[64];
    const std::size_t n = std::min<std::size_t>(64, c.outbox.size());
    for (std::size_t i = 0; i < n; ++i) batch[i] = &c.outbox[i];
    std::size_t sent = 0;
    const int e = send_messages(c.fd, batch, n, true, sent);
    c.outbox.erase(c.outbox.begin(), c.outbox.begin() + static_cast<std::ptrdiff_t>(sent));
    if (e != 0) return;  // EAGAIN: poll for POLLOUT and retry; else the read side sees the hang-up
  }
}

std::size_t BusDaemon::participant_count() const {
  return static_cast<std::size_t>(std::count_if(
      clients_.begin(), clients_.end(), [](const auto& kv) { return kv.second->participant(); }));
}

bool BusDaemon::all_participants_blocked() const {
  bool any = false;
  for (const auto& [id, c] : clients_) {
    if (!c->hello_done) return false;  // a joining client holds time until it says who it is
    if (!c->participant()) continue;
    any = true;
    if (!c->blocked) return false;
  }
  // With nobody left to hold it, time runs only to send what departed clients had queued.
  return any || in_flight_ || !held_.empty();
}

void BusDaemon::drop_client(std::uint32_t id, const char* why) {
  auto it = clients_.find(id);
  if (it == clients_.end()) return;
  log(fmt::format("client {} '{}' left ({})", id, it->second->name, why));
  // Frames it queued are on their way, as with a CAN controller's transmit buffer: they still go.
  for (Pending& p : it->second->tx_queue) held_.push_back(p);
  ::close(it->second->fd);
  if (in_flight_ && in_flight_->client == id)
    in_flight_->client = std::numeric_limits<std::uint32_t>::max();
  clients_.erase(it);
}

bool BusDaemon::matches(const Client& c, const CanFrame& f) const {
  if (f.flags & kFlagError) return (c.flags & kHelloReceiveErrors) != 0;
  if (c.filters.empty()) return true;
  return std::any_of(c.filters.begin(), c.filters.end(), [&](const CanFilter& flt) {
    return (f.id & flt.mask) == (flt.id & flt.mask);
  });
}

void BusDaemon::handle_message(Client& c, const WireMessage& m) {
  if (!c.hello_done && m.type != MsgType::kHello) {
    WireMessage err;
    err.type = MsgType::kError;
    std::snprintf(err.name, sizeof(err.name), "expected HELLO first");
    queue_to(c, err);
    return;
  }
  switch (m.type) {
    case MsgType::kHello: {
      if (m.arg != kProtocolVersion) {
        WireMessage err;
        err.type = MsgType::kError;
        std::snprintf(err.name, sizeof(err.name), "protocol %lld, bus has %u",
                      static_cast<long long>(m.arg % 1000), kProtocolVersion);
        queue_to(c, err);
        return;
      }
      c.name.assign(m.name, strnlen(m.name, sizeof(m.name)));
      c.flags = m.flags;
      c.filters.assign(m.filters, m.filters + m.n);
      c.hello_done = true;
      WireMessage w;
      w.type = MsgType::kWelcome;
      w.t_ns = now_ns();
      w.arg = options_.virtual_time ? 1 : 0;
      w.flags = started_ ? 1 : 0;
      queue_to(c, w);
      log(fmt::format("client {} '{}' joined", c.id, c.name));
      break;
    }
    case MsgType::kSend: {
      if (c.flags & (kHelloObserver | kHelloControl) || !is_valid(m.frame)) {
        ++c.dropped;
        break;
      }
      c.tx_queue.push_back({m.frame, c.id, now_ns(), false});
      ++c.tx_frames;
      break;
    }
    case MsgType::kFilters:
      c.filters.assign(m.filters, m.filters + m.n);
      break;
    case MsgType::kWakeFilters:
      c.wake_filters.assign(m.filters, m.filters + m.n);
      break;
    case MsgType::kBlock:
      c.blocked = true;
      c.wake_ns = m.t_ns;
      c.wake_on_frame = m.arg != 0;
      break;
    case MsgType::kStart:
      start_requested_ = true;
      expected_participants_ = m.arg;
      break;
    case MsgType::kFaultAdd:
      faults_.push_back(m.fault);
      fault_counts_.push_back(0);
      error_frame_done_.push_back(false);
      break;
    case MsgType::kFaultClear:
      faults_.clear();
      fault_counts_.clear();
      error_frame_done_.clear();
      break;
    case MsgType::kStatsRequest:
      send_stats(c);
      break;
    case MsgType::kShutdown:
      stop_.store(true);
      break;
    default:
      break;
  }
}

void BusDaemon::send_stats(Client& c) {
  for (const auto& [id, s] : id_stats_) {
    WireMessage m;
    m.type = MsgType::kStats;
    m.stats = {};
    m.stats.kind = 0;
    m.stats.id = id;
    m.stats.frames = s.frames;
    m.stats.bits = s.bits;
    m.stats.dropped = s.dropped;
    queue_to(c, m);
  }
  for (const auto& [id, cl] : clients_) {
    if (!cl->hello_done) continue;
    WireMessage m;
    m.type = MsgType::kStats;
    m.stats = {};
    m.stats.kind = 1;
    m.stats.id = id;
    m.stats.frames = cl->tx_frames;
    m.stats.bits = cl->rx_frames;
    m.stats.dropped = cl->dropped;
    m.stats.overruns = cl->overruns;
    std::snprintf(m.stats.name, sizeof(m.stats.name), "%s", cl->name.c_str());
    queue_to(c, m);
  }
  WireMessage bus;
  bus.type = MsgType::kStats;
  bus.stats = {};
  bus.stats.kind = 2;
  bus.stats.busy_ns = busy_ns_;
  bus.stats.elapsed_ns = now_ns() - start_ns_;
  bus.stats.dropped = bus_dropped_;
  queue_to(c, bus);
  WireMessage end;
  end.type = MsgType::kStatsEnd;
  end.t_ns = now_ns();
  queue_to(c, end);
}

void BusDaemon::try_start_transmission(std::int64_t now) {
  if (in_flight_ || !started_) return;
  // Candidates: each client's oldest frame, delayed frames now due, a babbling node, and an
  // error frame whose time has come.
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultRule& f = faults_[i];
    if (f.action == FaultAction::kErrorFrame && !error_frame_done_[i] && f.start_ns <= now) {
      error_frame_done_[i] = true;
      CanFrame ef;
      ef.id = 0x080;  // CAN_ERR_BUSERROR, as candump shows it
      ef.flags = kFlagError;
      ef.len = 8;
      const int bits = frame_bits(ef);
      in_flight_ = InFlight{ef, 0, now + bits_to_ns(bits, options_.bitrate_bps), false};
      busy_ns_ += bits_to_ns(bits, options_.bitrate_bps);
      return;
    }
  }
  bool bus_off = false;
  for (const FaultRule& f : faults_) {
    if (f.action == FaultAction::kBusOff && f.start_ns <= now && now < f.end_ns) bus_off = true;
  }
  const Pending* best = nullptr;
  Client* best_client = nullptr;
  std::size_t best_held = held_.size();
  auto better = [&](const Pending& p, const Client* owner) {
    if (!best) return true;
    const int a = arbitration_key(p.frame), b = arbitration_key(best->frame);
    if (a != b) return a < b;
    const std::string& na = owner ? owner->name : std::string();
    const std::string& nb = best_client ? best_client->name : std::string();
    if (na != nb) return na < nb;
    return p.client < best->client;
  };
  for (auto& [id, c] : clients_) {
    if (c->tx_queue.empty()) continue;
    if (c->tx_queue.front().ready_ns > now) continue;  // real time: sent after `now`
    if (bus_off) {
      // The controllers are bus-off: what they send now is lost, and counted.
      for (const Pending& p : c->tx_queue) {
        ++id_stats_[p.frame.id].dropped;
        ++c->dropped;
        ++bus_dropped_;
      }
      c->tx_queue.clear();
      continue;
    }
    if (better(c->tx_queue.front(), c.get())) {
      best = &c->tx_queue.front();
      best_client = c.get();
      best_held = held_.size();
    }
  }
  if (bus_off) return;
  for (std::size_t i = 0; i < held_.size(); ++i) {
    if (held_[i].ready_ns > now) continue;
    auto it = clients_.find(held_[i].client);
    Client* owner = it == clients_.end() ? nullptr : it->second.get();
    if (better(held_[i], owner)) {
      best = &held_[i];
      best_client = owner;
      best_held = i;
    }
  }
  Pending babble;
  bool babbling = false;
  const bool anyone_listening = participant_count() > 0;
  for (const FaultRule& f : faults_) {
    if (anyone_listening && f.action == FaultAction::kBabble && f.start_ns <= now &&
        now < f.end_ns) {
      babble = {f.frame, 0, now, false};
      babbling = true;
    }
  }
  if (babbling && better(babble, nullptr)) {
    best = &babble;
    best_client = nullptr;
    best_held = held_.size();
  }
  if (!best) return;

  Pending chosen = *best;
  if (best == &babble) {
    // The babbling node's frames are not anybody's; they occupy the bus.
  } else if (best_held < held_.size()) {
    held_.erase(held_.begin() + static_cast<std::ptrdiff_t>(best_held));
  } else {
    best_client->tx_queue.pop_front();
  }
  // Faults that act on this frame.
  bool drop = false;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    FaultRule& f = faults_[i];
    if (f.action != FaultAction::kDrop && f.action != FaultAction::kDelay &&
        f.action != FaultAction::kCorrupt)
      continue;
    if (now < f.start_ns || now >= f.end_ns) continue;
    if ((chosen.frame.id & f.filter_mask) != (f.filter_id & f.filter_mask)) continue;
    if (f.max_count != 0 && fault_counts_[i] >= f.max_count) continue;
    if (f.action == FaultAction::kDelay) {
      if (chosen.delayed) continue;
      ++fault_counts_[i];
      chosen.delayed = true;
      chosen.ready_ns = now + f.value;
      held_.push_back(chosen);
      try_start_transmission(now);  // the bus is free for somebody else
      return;
    }
    ++fault_counts_[i];
    if (f.action == FaultAction::kDrop) drop = true;
    if (f.action == FaultAction::kCorrupt && f.byte_index < 8) {
      chosen.frame.data[f.byte_index] ^= static_cast<std::uint8_t>(f.value);
    }
  }
  const int bits = frame_bits(chosen.frame);
  const std::int64_t duration = bits_to_ns(bits, options_.bitrate_bps);
  in_flight_ = InFlight{chosen.frame, chosen.client, now + duration, drop};
  busy_ns_ += duration;
  IdStats& s = id_stats_[chosen.frame.id];
  ++s.frames;
  s.bits += static_cast<std::uint64_t>(bits);
  if (drop) {
    ++s.dropped;
    ++bus_dropped_;
  }
}

void BusDaemon::finish_transmission() {
  const InFlight done = *in_flight_;
  in_flight_.reset();
  if (done.drop) return;
  WireMessage m;
  m.type = MsgType::kFrame;
  m.frame = done.frame;
  // In real time the frame reaches receivers now (at or just after its end of transmission).
  m.t_ns = options_.virtual_time ? done.end_ns : std::max(done.end_ns, real_now_ns());
  for (auto& [id, c] : clients_) {
    if (!c->hello_done || (c->flags & kHelloControl)) continue;
    const bool own = id == done.client;
    if (own && !(c->flags & (kHelloReceiveOwn | kHelloObserver))) continue;
    if (!(c->flags & kHelloObserver) && !matches(*c, done.frame)) continue;
    ++c->rx_frames;
    m.arg = static_cast<std::int64_t>(c->overruns);
    const bool wakes =
        options_.virtual_time && c->blocked && c->wake_on_frame &&
        (c->wake_filters.empty() ||
         std::any_of(c->wake_filters.begin(), c->wake_filters.end(), [&](const CanFilter& w) {
           return (done.frame.id & w.mask) == (w.id & w.mask);
         }));
    m.flags = wakes ? 1 : 0;
    queue_to(*c, m);
    if (wakes) c->blocked = false;
  }
}

void BusDaemon::wake_due_clients(std::int64_t now) {
  for (auto& [id, c] : clients_) {
    if (c->participant() && c->blocked && c->wake_ns <= now) {
      c->blocked = false;
      WireMessage w;
      w.type = MsgType::kWake;
      w.t_ns = now;
      queue_to(*c, w);
    }
  }
}

std::int64_t BusDaemon::next_event_ns() const {
  std::int64_t t = kNever;
  if (in_flight_) t = std::min(t, in_flight_->end_ns);
  for (const Pending& p : held_) t = std::min(t, p.ready_ns);
  const std::int64_t now = now_ns();
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultRule& f = faults_[i];
    if (f.start_ns > now &&
        (f.action == FaultAction::kBabble || f.action == FaultAction::kErrorFrame ||
         f.action == FaultAction::kBusOff)) {
      t = std::min(t, f.start_ns);
    }
    if (f.action == FaultAction::kBusOff && f.end_ns > now && f.start_ns <= now)
      t = std::min(t, f.end_ns);
  }
  if (options_.virtual_time) {
    for (const auto& [id, c] : clients_) {
      if (c->participant() && c->blocked) t = std::min(t, c->wake_ns);
    }
  }
  return t;
}

void BusDaemon::advance_virtual_time() {
  if (!started_ && start_requested_ &&
      participant_count() >=
          static_cast<std::size_t>(std::max<std::int64_t>(expected_participants_, 0))) {
    started_ = true;
    log(fmt::format("virtual time started with {} participants", participant_count()));
  }
  if (!started_) return;
  while (all_participants_blocked()) {
    // Everyone has said what they do at this instant: arbitrate what was queued.
    try_start_transmission(virtual_now_ns_);
    const std::int64_t t = next_event_ns();
    if (t == kNever) return;  // nothing will ever happen: wait for a client
    virtual_now_ns_ = std::max(virtual_now_ns_, t);
    if (in_flight_ && in_flight_->end_ns <= virtual_now_ns_) finish_transmission();
    wake_due_clients(virtual_now_ns_);
  }
}

int BusDaemon::run() {
  std::vector<pollfd> fds;
  std::vector<std::uint32_t> ids;
  std::vector<WireMessage> inbox(64);
  while (!stop_.load()) {
    fds.clear();
    ids.clear();
    fds.push_back({listen_fd_, POLLIN, 0});
    fds.push_back({wake_pipe_[0], POLLIN, 0});
    for (auto& [id, c] : clients_) {
      fds.push_back({c->fd, static_cast<short>(POLLIN | (c->outbox.empty() ? 0 : POLLOUT)), 0});
      ids.push_back(id);
    }
    // Real time: wake exactly at the next end of transmission (ppoll has ns resolution).
    timespec timeout{};
    timespec* timeout_ptr = nullptr;
    if (!options_.virtual_time) {
      const std::int64_t t = next_event_ns();
      if (t != kNever) {
        const std::int64_t wait_ns = std::max<std::int64_t>(0, t - real_now_ns());
        timeout = {static_cast<time_t>(wait_ns / 1'000'000'000),
                   static_cast<long>(wait_ns % 1'000'000'000)};
        timeout_ptr = &timeout;
      }
    }
    const int r = ::ppoll(fds.data(), fds.size(), timeout_ptr, nullptr);
    if (r < 0 && errno != EINTR) {
      std::fprintf(stderr, "zenith-canbus: poll: %s\n", errno_text(errno).c_str());
      return 1;
    }
    if (r > 0) {
      if (fds[0].revents & POLLIN) accept_client();
      if (fds[1].revents & POLLIN) {
        char buf[16];
        while (::read(wake_pipe_[0], buf, sizeof(buf)) > 0) {
        }
      }
      for (std::size_t i = 0; i < ids.size(); ++i) {
        auto it = clients_.find(ids[i]);
        if (it == clients_.end()) continue;
        Client& c = *it->second;
        const short ev = fds[i + 2].revents;
        if (ev & POLLOUT) flush(c);
        if (ev & (POLLIN | POLLHUP | POLLERR)) {
          for (;;) {
            std::size_t n = 0;
            const int e = receive_messages(c.fd, inbox.data(), inbox.size(), true, n);
            for (std::size_t k = 0; k < n; ++k) handle_message(c, inbox[k]);
            if (e == EAGAIN || e == EWOULDBLOCK) break;
            if (e != 0) {
              drop_client(ids[i], e == ECONNRESET ? "closed" : errno_text(e).c_str());
              break;
            }
            if (n < inbox.size()) break;
          }
        }
      }
    }
    if (options_.virtual_time) {
      advance_virtual_time();
    } else {
      const std::int64_t now = real_now_ns();
      // Frames queued behind one that ended start at its end, back to back, not at `now`.
      while (in_flight_ && in_flight_->end_ns <= now) {
        const std::int64_t end = in_flight_->end_ns;
        finish_transmission();
        try_start_transmission(end);
      }
      try_start_transmission(now);
    }
  }
  return 0;
}

}  // namespace zenith::can::sim
