#include "can_frames/sim/sim_bus.hpp"

#include "can_frames/bus/real_time_clock.hpp"

#include <poll.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <fmt/format.h>
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <limits>
#include <utility>

namespace zenith::can::sim {
namespace {

constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();
// A dead daemon rings no bell: long waits look at its socket this often.
constexpr std::int64_t kLivenessCheckNs = 100'000'000;

bool confined_to_one_cpu() noexcept {
  cpu_set_t set;
  CPU_ZERO(&set);
  return ::sched_getaffinity(0, sizeof(set), &set) == 0 && CPU_COUNT(&set) == 1;
}

void close_all(const int* fds, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    if (fds[i] >= 0) ::close(fds[i]);
  }
}

}  // namespace

int connect_to_daemon(const std::string& path, const WireMessage& hello, WireMessage& welcome,
                      int* fds, std::size_t max_fds, std::size_t& received_fds) {
  received_fds = 0;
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
  const int e = receive_message_with_fds(fd, welcome, fds, max_fds, received_fds);
  if (e != 0 || welcome.type != MsgType::kWelcome) {
    ::close(fd);
    close_all(fds, received_fds);
    received_fds = 0;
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
  int fds[2] = {-1, -1};
  std::size_t nfds = 0;
  fd_ = connect_to_daemon(socket_path, hello, welcome, fds, 2, nfds);
  try {
    if (nfds != 2) {
      throw BusError(
          fmt::format("{}: the bus passed no shared memory (a zenith-canbus of another "
                      "version?)",
                      uri_));
    }
    bell_memory_ = SharedMemory::map(std::exchange(fds[0], -1), sizeof(BellPage), uri_);
    if ((welcome.arg & 1) != 0) {
      timeline_memory_ =  // not populated: see BusDaemon
          SharedMemory::map(std::exchange(fds[1], -1), SharedTimeline::bytes(), uri_, false);
      timeline_ = SharedTimeline::attach(timeline_memory_.data(), timeline_memory_.size(), uri_);
      slot_ = welcome.reserved;
      client_id_ = static_cast<std::uint32_t>(welcome.arg >> 32);
      if (slot_ >= kMaxSlots) throw BusError(fmt::format("{}: the bus gave no slot", uri_));
    } else {
      channel_memory_ = SharedMemory::map(std::exchange(fds[1], -1), channel_bytes(), uri_);
      channel_ = open_channel_as_client(channel_memory_, uri_);
    }
    if (static_cast<BellPage*>(bell_memory_.data())->magic != kChannelMagic)
      throw BusError(fmt::format("{}: the bus's bell page has an unexpected layout", uri_));
  } catch (...) {
    close_all(fds, 2);
    ::close(fd_);
    throw;
  }
  auto* page = static_cast<BellPage*>(bell_memory_.data());
  daemon_bell_ = &page->bell;
  waking_ = &page->waking;
  daemon_cpu_ = &page->daemon_cpu;
  spin_ns_ = std::clamp<std::int64_t>(
      timeline_.valid() ? timeline_.header().spin_ns : channel_.header->spin_ns, 0, 10'000'000);
  if (!timeline_.valid())
    timer_lead_ns_ = std::clamp<std::int64_t>(channel_.header->timer_lead_ns, 0, 10'000'000);
  // An observer keeps a real-time clock even on a virtual-time bus: it never blocks the
  // daemon, it just reads frames (with their virtual timestamps) as they come.
  virtual_ = (welcome.arg & 1) != 0 && !observer;
  observer_ = observer;
  // An observer of virtual time holds nobody up: spinning, it would only take a CPU from
  // the participants.
  if ((welcome.arg & 1) != 0 && observer) spin_ns_ = 0;
  // On one CPU the participant whose turn it is can only run there: hand it the CPU.
  yield_wait_ = virtual_ && confined_to_one_cpu();
  virtual_now_ns_ = welcome.t_ns;
  if (timeline_.valid()) waking_ = &timeline_.header().waking;
  scratch_.type = MsgType::kSend;
}

SimBus::~SimBus() {
  if (timeline_.valid()) {
    // Frames sent just before leaving still go out; time goes on without us at once.
    const TimelineLock lock(timeline_, client_lock_tag(client_id_));
    timeline_.leave(slot_, client_id_);
    timeline_.advance();
    ::close(fd_);
    return;
  }
  // Frames sent just before leaving are in the ring ahead of the BYE: they still go out.
  WireMessage bye;
  bye.type = MsgType::kBye;
  if (!closed_ && channel_.out.push(&bye, wire_size(bye)) == RingWriter::Push::kOk)
    ring(*daemon_bell_, waking_);
  ::close(fd_);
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
  stats_.rx_overruns =
      std::max<std::uint64_t>(stats_.rx_overruns, static_cast<std::uint64_t>(m.arg));
}

BusStatus SimBus::push(const WireMessage& m) noexcept {
  switch (channel_.out.push(&m, wire_size(m))) {
    case RingWriter::Push::kOk:
      return BusStatus::kOk;
    case RingWriter::Push::kFull:
      return BusStatus::kBufferFull;
    case RingWriter::Push::kCorrupt:
      break;
  }
  ++stats_.io_errors;
  closed_ = true;
  return BusStatus::kClosed;
}

bool SimBus::take(WireMessage& m) noexcept {
  std::size_t len = 0;
  const RingReader::Pop r = channel_.in.pop(&m, sizeof(m), len);
  if (r == RingReader::Pop::kEmpty) return false;
  if (r == RingReader::Pop::kCorrupt || !is_well_formed(m, len) || m.type == MsgType::kError) {
    if (m.type != MsgType::kError) ++stats_.io_errors;
    closed_ = true;
    return false;
  }
  // The daemon waits for room when it has more for us: tell it we made some.
  std::atomic_thread_fence(std::memory_order_seq_cst);
  if (channel_.header->backlog.load(std::memory_order_relaxed) != 0) ring(*daemon_bell_, waking_);
  return true;
}

bool SimBus::slot_lost() const noexcept {
  const TimelineSlot& s = my_slot();
  return timeline_.header().closed.load(std::memory_order_acquire) != 0 ||
         s.state.load(std::memory_order_acquire) != SlotState::kActive || s.client_id != client_id_;
}

bool SimBus::daemon_gone() noexcept {
  if (timeline_.valid() ? slot_lost()
                        : channel_.header->closed.load(std::memory_order_acquire) != 0)
    return true;
  // After the WELCOME the daemon writes to the socket only to close it (or to say why first).
  pollfd p{fd_, POLLIN, 0};
  return ::poll(&p, 1, 0) > 0 && (p.revents & (POLLIN | POLLHUP | POLLERR)) != 0;
}

void SimBus::wait_for_daemon(std::uint32_t key, std::int64_t deadline_ns) noexcept {
  const std::int64_t check = monotonic_now_ns() + kLivenessCheckNs;
  SpinPolicy policy;
  policy.spin_ns = spin_ns_;
  policy.waking = waking_;
  policy.ringer_cpu = daemon_cpu_;
  policy.spinning_cpu = &channel_.header->spinning_cpu;
  if (wait(channel_.header->client_bell, key, std::min(deadline_ns, check), policy)) return;
  if (check < deadline_ns && daemon_gone()) closed_ = true;
}

void SimBus::wait_for_wire(std::uint32_t key, std::int64_t t_ns) noexcept {
  // Sleep to shortly before the end, spin the rest: no other process needs to run for the
  // frame to arrive, so its time on the wire hides our own wake-up.
  // The kernel may fire our timer up to this thread's timer slack late (50 µs by default, 0
  // under SCHED_FIFO): spin that much longer.
  const int slack = ::prctl(PR_GET_TIMERSLACK, 0UL, 0UL, 0UL, 0UL);
  SpinPolicy policy;
  policy.waking = waking_;
  policy.lead_ns = timer_lead_ns_ + std::max(slack, 0);
  wait(channel_.header->client_bell, key, t_ns, policy);
}

void SimBus::wait_in_slot(std::uint32_t key, std::int64_t deadline_ns) noexcept {
  const std::int64_t check = monotonic_now_ns() + kLivenessCheckNs;
  SpinPolicy policy;
  policy.spin_ns = virtual_ ? spin_ns_ : 0;  // an observer holds nobody up
  policy.waking = waking_;
  policy.yield_first = yield_wait_;
  if (wait(my_slot().bell, key, std::min(deadline_ns, check), policy)) return;
  if (check < deadline_ns && daemon_gone()) closed_ = true;
}

BusStatus SimBus::send(const CanFrame& frame) noexcept {
  if (!is_valid(frame)) return BusStatus::kInvalidFrame;
  if (closed_) return BusStatus::kClosed;
  if (timeline_.valid()) {
    if (!virtual_) return BusStatus::kInvalidFrame;  // an observer never sends
    if (slot_lost()) {
      closed_ = true;
      return BusStatus::kClosed;
    }
    // It waits for the bus in our slot; nobody looks before we block.
    if (!my_slot().tx.push({frame, virtual_now_ns_})) {
      ++stats_.tx_dropped;
      return BusStatus::kBufferFull;
    }
    my_slot().tx_pending = 1;
    ++my_slot().tx_frames;
    ++stats_.tx_frames;
    return BusStatus::kOk;
  }
  scratch_.frame = frame;
  scratch_.t_ns = monotonic_now_ns();  // the bus starts it from this stamp
  const BusStatus s = push(scratch_);
  if (s == BusStatus::kOk) {
    ++stats_.tx_frames;
    ring(*daemon_bell_, waking_);
  } else if (s == BusStatus::kBufferFull) {
    ++stats_.tx_dropped;
  }
  return s;
}

BusStatus SimBus::block_until(std::int64_t t_ns, bool frame_wakes) noexcept {
  if (!timeline_.valid()) return BusStatus::kClosed;  // virtual time comes with the timeline
  TimelineSlot& s = my_slot();
  {
    const TimelineLock lock(timeline_, client_lock_tag(client_id_));
    if (slot_lost()) {
      closed_ = true;
      return BusStatus::kClosed;
    }
    s.wake_ns = t_ns;
    s.wake_on_frame = frame_wakes ? 1 : 0;
    s.blocked.store(1, std::memory_order_relaxed);
    // The last to block moves time on, and may wake itself (then no hand-over at all).
    timeline_.advance();
  }
  for (;;) {
    const std::uint32_t key = doorbell_key(s.bell);
    if (s.blocked.load(std::memory_order_acquire) == 0) break;
    if (closed_ || slot_lost()) {
      closed_ = true;
      return BusStatus::kClosed;
    }
    wait_in_slot(key, kNever);
  }
  if (slot_lost()) {
    closed_ = true;
    return BusStatus::kClosed;
  }
  virtual_now_ns_ =
      std::max(virtual_now_ns_, timeline_.header().now_ns.load(std::memory_order_acquire));
  // Everything delivered while we slept, the frame that woke us (if one did) last.
  bool by_frame = false;
  RxEntry e;
  while (s.rx.pop(e)) {
    note_entry(e);
    queue_push({e.frame, e.t_ns, (e.flags & kRxOwn) != 0});
    by_frame = (e.flags & kRxWakes) != 0;
  }
  stats_.rx_overruns = std::max<std::uint64_t>(stats_.rx_overruns, s.overruns);
  return frame_wakes && by_frame ? BusStatus::kOk : BusStatus::kTimeout;
}

void SimBus::note_entry(const RxEntry& e) noexcept {
  ++stats_.rx_frames;
  if (e.frame.flags & kFlagError) ++stats_.error_frames;
  stats_.rx_overruns = std::max<std::uint64_t>(stats_.rx_overruns, e.overruns);
}

BusStatus SimBus::observe(TimedFrame& out, std::int64_t deadline_ns) noexcept {
  TimelineSlot& s = my_slot();
  for (;;) {
    const std::uint32_t key = doorbell_key(s.bell);
    RxEntry e;
    if (s.rx.pop(e)) {
      note_entry(e);
      stats_.rx_overruns = std::max<std::uint64_t>(stats_.rx_overruns, s.overruns);
      out = {e.frame, e.t_ns, (e.flags & kRxOwn) != 0};
      return BusStatus::kOk;
    }
    stats_.rx_overruns = std::max<std::uint64_t>(stats_.rx_overruns, s.overruns);
    if (closed_ || slot_lost()) {
      closed_ = true;
      return BusStatus::kClosed;
    }
    if (monotonic_now_ns() >= deadline_ns) return BusStatus::kTimeout;
    wait_in_slot(key, deadline_ns);
  }
}

BusStatus SimBus::receive(TimedFrame& out, std::int64_t deadline_ns) noexcept {
  if (queue_pop(out)) return BusStatus::kOk;
  if (closed_) return BusStatus::kClosed;
  if (timeline_.valid() && !virtual_) return observe(out, deadline_ns);
  if (virtual_) {
    for (;;) {
      if (deadline_ns <= virtual_now_ns_) return BusStatus::kTimeout;
      const BusStatus s = block_until(deadline_ns, true);
      if (s == BusStatus::kClosed) return s;
      // Woken by a frame, by a queue half full, or at the deadline with frames that did not
      // wake us: oldest first.
      if (queue_pop(out)) return BusStatus::kOk;
    }
  }
  WireMessage m;
  for (;;) {
    const std::uint32_t key = doorbell_key(channel_.header->client_bell);
    while (!has_due_ && take(m)) {
      if (m.type != MsgType::kFrame) continue;
      note_frame(m);
      due_ = {m.frame, m.t_ns, (m.flags & kFrameOwn) != 0, (m.flags & kFrameAborted) != 0};
      has_due_ = true;
    }
    if (has_due_) {
      // Ours once its end of transmission has passed, as on a real bus.
      const std::int64_t now = monotonic_now_ns();
      if (due_.t_ns <= now) {
        out = due_;
        has_due_ = false;
        return BusStatus::kOk;
      }
      if (now >= deadline_ns) return BusStatus::kTimeout;
      wait_for_wire(key, std::min(due_.t_ns, deadline_ns));
      continue;
    }
    if (closed_ || channel_.header->closed.load(std::memory_order_acquire) != 0) {
      closed_ = true;
      return BusStatus::kClosed;
    }
    if (monotonic_now_ns() >= deadline_ns) return BusStatus::kTimeout;
    wait_for_daemon(key, deadline_ns);
  }
}

bool SimBus::abort_pending() noexcept {
  if (closed_ || observer_) return false;  // an observer sends nothing
  if (timeline_.valid()) {
    // We hold time, so no arbitration takes from our queue meanwhile; what is on the wire
    // left it already.
    const TimelineLock lock(timeline_, client_lock_tag(client_id_));
    TxEntry e;
    while (my_slot().tx.pop(e)) {
      (void)queue_push({e.frame, virtual_now_ns_, true, true});
    }
    return true;
  }
  WireMessage m;
  m.type = MsgType::kAbort;
  if (push(m) != BusStatus::kOk) return false;  // in the ring behind our sends
  ring(*daemon_bell_, waking_);
  return true;
}

BusStatus SimBus::set_filters(std::span<const CanFilter> filters) noexcept {
  if (filters.size() > kMaxFilters) return BusStatus::kInvalidFrame;
  if (closed_) return BusStatus::kClosed;
  if (timeline_.valid()) {
    // Frames delivered from the next arbitration on (we hold time: none before).
    const TimelineLock lock(timeline_, client_lock_tag(client_id_));
    TimelineSlot& s = my_slot();
    s.n_filters = static_cast<std::uint16_t>(filters.size());
    std::copy(filters.begin(), filters.end(), s.filters);
    return BusStatus::kOk;
  }
  WireMessage m;
  m.type = MsgType::kFilters;
  m.n = static_cast<std::uint16_t>(filters.size());
  std::copy(filters.begin(), filters.end(), m.filters);
  const BusStatus s = push(m);  // in the ring, in order with the sends
  if (s == BusStatus::kOk) ring(*daemon_bell_, waking_);
  return s;
}

BusStatus SimBus::set_wake_filters(std::span<const CanFilter> filters,
                                   std::span<const QuietFrame> quiet) noexcept {
  if (filters.size() > kMaxFilters || quiet.size() > kMaxQuietFrames)
    return BusStatus::kInvalidFrame;
  if (closed_) return BusStatus::kClosed;
  if (!virtual_) return BusStatus::kOk;
  const TimelineLock lock(timeline_, client_lock_tag(client_id_));
  TimelineSlot& s = my_slot();
  s.n_wake_filters = static_cast<std::uint16_t>(filters.size());
  std::copy(filters.begin(), filters.end(), s.wake_filters);
  s.n_quiet = static_cast<std::uint16_t>(quiet.size());
  std::copy(quiet.begin(), quiet.end(), s.quiet);
  return BusStatus::kOk;
}

std::int64_t SimBus::SimClock::now_ns() noexcept {
  return bus_.virtual_ ? bus_.virtual_now_ns_ : monotonic_now_ns();
}

BusStatus SimBus::SimClock::sleep_until(std::int64_t t_ns) noexcept {
  if (!bus_.virtual_) {
    RealTimeClock real;
    return real.sleep_until(t_ns);
  }
  if (bus_.closed_) return t_ns <= bus_.virtual_now_ns_ ? BusStatus::kOk : BusStatus::kClosed;
  // A queue half full wakes us early (the frames wait in the local queue): sleep on.
  while (bus_.virtual_now_ns_ < t_ns) {
    if (bus_.block_until(t_ns, false) == BusStatus::kClosed) return BusStatus::kClosed;
  }
  return BusStatus::kOk;
}

}  // namespace zenith::can::sim
