// The virtual-time scheduler over the shared arena (shared_timeline.hpp): what goes on the wire
// next is the bus's one arbiter's call (bus_arbiter.hpp), as in real time; here are the wire's
// end before wake-ups at the same instant, and who is woken.
#include "can_frames/sim/shared_timeline.hpp"

#include <sched.h>

#include <fmt/format.h>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <limits>
#include <new>

#include "can_frames/bus/real_time_clock.hpp"
#include "can_frames/sim/bus_arbiter.hpp"

namespace zenith::can::sim {
namespace {

constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();
// An observer is rung when this much waits for it (and by the daemon every few ms): ringing it
// per frame would cost a system call per frame.
constexpr std::size_t kObserverRingFill = kSlotRxCapacity / 8;
// A participant that frames do not wake (its wake filters) is woken when its queue is this
// full, so that it never loses frames to a deadline set too far: a recorder can sleep until
// its next command and still read everything (deterministic: the fill depends only on the
// frames).
constexpr std::size_t kParticipantRingFill = kSlotRxCapacity / 2;

bool is_quiet(const TimelineSlot& s, const CanFrame& f) noexcept {
  for (std::uint16_t i = 0; i < s.n_quiet; ++i) {
    const QuietFrame& q = s.quiet[i];
    if ((f.id & q.mask) == (q.id & q.mask) && f.len == q.len && f.len >= 1 &&
        f.data[0] == q.data0 && (f.flags & (kFlagRtr | kFlagError | kFlagExtended)) == 0)
      return true;
  }
  return false;
}

bool any_match(const CanFilter* filters, std::uint16_t n, std::uint32_t id) noexcept {
  for (std::uint16_t i = 0; i < n; ++i) {
    if ((id & filters[i].mask) == (filters[i].id & filters[i].mask)) return true;
  }
  return false;
}

}  // namespace

SharedTimeline SharedTimeline::create(void* zeroed_memory, std::int64_t bitrate_bps,
                                      std::int64_t spin_ns) noexcept {
  auto* arena = new (zeroed_memory) TimelineArena;
  arena->header.bitrate_bps = bitrate_bps;
  arena->header.spin_ns = spin_ns;
  return SharedTimeline(arena);
}

SharedTimeline SharedTimeline::attach(void* memory, std::size_t size, const std::string& what) {
  if (memory == nullptr || size < sizeof(TimelineArena)) {
    throw BusError(
        fmt::format("{}: the bus's timeline is {} bytes, expected {} (a zenith-canbus "
                    "of another version?)",
                    what, size, sizeof(TimelineArena)));
  }
  auto* arena = static_cast<TimelineArena*>(memory);
  if (arena->header.magic != kTimelineMagic || arena->header.version != kTimelineVersion) {
    throw BusError(
        fmt::format("{}: the bus's timeline has an unexpected layout (a zenith-canbus "
                    "of another version?)",
                    what));
  }
  return SharedTimeline(arena);
}

std::uint32_t SharedTimeline::join(std::uint32_t client_id, const WireMessage& hello) noexcept {
  for (std::uint32_t i = 0; i < kMaxSlots; ++i) {
    TimelineSlot& s = slot(i);
    if (s.state.load(std::memory_order_relaxed) != SlotState::kFree) continue;
    s.client_id = client_id;
    s.flags = hello.flags;
    std::memset(s.name, 0, sizeof(s.name));
    std::memcpy(s.name, hello.name, std::min(sizeof(s.name) - 1, sizeof(hello.name)));
    s.n_filters = std::min<std::uint16_t>(hello.n, kMaxFilters);
    std::copy(hello.filters, hello.filters + s.n_filters, s.filters);
    s.n_wake_filters = 0;
    s.n_quiet = 0;
    s.blocked.store(0, std::memory_order_relaxed);
    s.wake_ns = 0;
    s.wake_on_frame = 0;
    s.tx_frames = s.rx_frames = s.overruns = s.dropped = 0;
    s.tx.reset();
    s.rx.reset();
    s.tx_pending = 0;
    s.state.store(SlotState::kActive, std::memory_order_release);
    header().slots_used = std::max(header().slots_used, i + 1);
    return i;
  }
  return kNoSlot;
}

void SharedTimeline::leave(std::uint32_t index, std::uint32_t client_id) noexcept {
  if (index >= kMaxSlots) return;
  TimelineSlot& s = slot(index);
  if (s.state.load(std::memory_order_relaxed) == SlotState::kFree || s.client_id != client_id)
    return;
  // Frames it queued are on their way, as with a CAN controller's transmit buffer.
  TxEntry e;
  while (s.tx.pop(e)) hold({e.frame, kNoSlot, s.client_id, e.ready_ns, 0});
  if (header().in_flight && header().wire.slot == index) header().wire.slot = kNoSlot;
  for (std::uint32_t i = 0; i < header().n_held; ++i) {
    if (header().held[i].slot == index) header().held[i].slot = kNoSlot;
  }
  s.blocked.store(0, std::memory_order_relaxed);
  s.state.store(SlotState::kFree, std::memory_order_release);
  while (header().slots_used > 0 &&
         slot(header().slots_used - 1).state.load(std::memory_order_relaxed) == SlotState::kFree)
    --header().slots_used;
  ++header().progress;
  ring(s.bell, &header().waking);  // a client still waiting there learns it is out
}

void SharedTimeline::request_start(std::int64_t expected) noexcept {
  header().start_requested = 1;
  header().expected_participants = expected;
}

bool SharedTimeline::add_fault(const FaultRule& rule) noexcept {
  if (header().n_faults >= kMaxFaultRules) return false;
  header().faults[header().n_faults++] = ActiveFault(rule);
  ++header().progress;
  return true;
}

void SharedTimeline::clear_faults() noexcept {
  header().n_faults = 0;
  ++header().progress;
}

std::size_t SharedTimeline::participant_count() const noexcept {
  std::size_t n = 0;
  for (std::uint32_t i = 0; i < header().slots_used; ++i) n += slot(i).participant() ? 1 : 0;
  return n;
}

bool SharedTimeline::all_participants_blocked() const noexcept {
  if (header().joining != 0) return false;  // a joining client holds time until it says who
  bool any = false;
  for (std::uint32_t i = 0; i < header().slots_used; ++i) {
    const TimelineSlot& s = slot(i);
    if (!s.participant()) continue;
    any = true;
    if (s.blocked.load(std::memory_order_relaxed) == 0) return false;
  }
  // With nobody left to hold it, time runs only to send what departed clients had queued.
  return any || header().in_flight != 0 || header().n_held != 0;
}

IdStatsEntry* SharedTimeline::id_stats(std::uint32_t id) noexcept {
  if (id < 2048) {
    IdStatsEntry& e = header().standard_ids[id];
    e.id = id;
    e.used = 1;
    return &e;
  }
  std::uint32_t h = (id * 2654435761u) % kExtendedStatsCapacity;
  for (std::size_t probe = 0; probe < kExtendedStatsCapacity; ++probe) {
    IdStatsEntry& e = header().extended_ids[h];
    if (e.used && e.id == id) return &e;
    if (!e.used) {
      e.used = 1;
      e.id = id;
      return &e;
    }
    h = (h + 1) % kExtendedStatsCapacity;
  }
  ++header().extended_stats_overflow;
  return nullptr;
}

void SharedTimeline::hold(const HeldFrame& f) noexcept {
  if (header().n_held >= kMaxHeldFrames) {
    // Lost, and counted as the bus's own loss.
    ++header().held_overflow;
    ++header().bus_dropped;
    if (IdStatsEntry* e = id_stats(f.frame.id)) ++e->dropped;
    return;
  }
  header().held[header().n_held++] = f;
}

TimelineSlot* SharedTimeline::owner(const HeldFrame& f) const noexcept {
  if (f.slot >= kMaxSlots) return nullptr;
  TimelineSlot& s = slot(f.slot);
  return s.state.load(std::memory_order_relaxed) == SlotState::kActive && s.client_id == f.client_id
             ? &s
             : nullptr;
}

void SharedTimeline::try_start_transmission(std::int64_t now) noexcept {
  TimelineHeader& h = header();
  if (h.in_flight || !h.started) return;
  BusArbiter arbiter({h.faults, h.n_faults}, now, h.bitrate_bps);
  if (const auto ef = arbiter.take_error_frame()) {
    h.wire = {ef->frame, kNoSlot, 0, now + ef->duration_ns, 0};
    h.in_flight = 1;
    h.busy_ns += ef->duration_ns;
    ++h.progress;
    return;
  }
  // The leading candidate: a slot's oldest frame or a held one.
  HeldFrame best{};
  std::uint32_t best_index = 0;
  bool best_held = false;
  for (std::uint32_t i = 0; i < header().slots_used; ++i) {
    TimelineSlot& s = slot(i);
    if (s.state.load(std::memory_order_relaxed) != SlotState::kActive) continue;
    if (s.tx_pending == 0) continue;
    TxEntry e;
    if (!s.tx.peek(e)) {
      s.tx_pending = 0;
      continue;
    }
    const BusArbiter::Offer offer = arbiter.offer({e.frame, e.ready_ns, s.client_id, s.name});
    if (offer == BusArbiter::Offer::kLost) drop_queue(s);
    if (offer != BusArbiter::Offer::kLeads) continue;
    best = {e.frame, i, s.client_id, e.ready_ns, 0};
    best_index = i;
  }
  std::uint32_t kept = 0;  // held frames lost to a bus-off go
  for (std::uint32_t k = 0; k < h.n_held; ++k) {
    const HeldFrame& f = h.held[k];
    const TimelineSlot* o = owner(f);
    const BusArbiter::Offer offer = arbiter.offer(
        {f.frame, f.ready_ns, f.client_id, o ? std::string_view(o->name) : "", f.delayed != 0});
    if (offer == BusArbiter::Offer::kLost) {
      count_loss(f);
      continue;
    }
    if (offer == BusArbiter::Offer::kLeads) {
      best = f;
      best_index = kept;
      best_held = true;
    }
    h.held[kept++] = f;
  }
  h.n_held = kept;
  const BusDecision d = arbiter.decide(participant_count() > 0);
  if (d.outcome == BusDecision::Outcome::kIdle) return;
  if (d.babble) {
    best = {d.transmission.frame, kNoSlot, 0, now, 0};
  } else if (best_held) {
    std::copy(h.held + best_index + 1, h.held + h.n_held, h.held + best_index);
    --h.n_held;
  } else {
    slot(best_index).tx.pop_front();
  }
  best.frame = d.transmission.frame;
  if (d.outcome == BusDecision::Outcome::kHold) {
    best.delayed = 1;
    best.ready_ns = d.hold_until_ns;
    hold(best);
    try_start_transmission(now);  // the bus is free for somebody else
    return;
  }
  const BusTransmission& tx = d.transmission;
  h.wire = {tx.frame, best.slot, best.client_id, now + tx.duration_ns, tx.drop ? 1u : 0u};
  h.in_flight = 1;
  ++h.progress;
  h.busy_ns += tx.duration_ns;
  if (IdStatsEntry* st = id_stats(tx.frame.id)) {
    ++st->frames;
    st->bits += static_cast<std::uint64_t>(tx.bits);
    if (tx.drop) ++st->dropped;
  }
  if (tx.drop) ++h.bus_dropped;
}

void SharedTimeline::drop_queue(TimelineSlot& s) noexcept {
  // The controllers are bus-off: what they send now is lost, and counted.
  TxEntry e;
  while (s.tx.pop(e)) {
    if (IdStatsEntry* st = id_stats(e.frame.id)) ++st->dropped;
    ++s.dropped;
    ++header().bus_dropped;
  }
  ++header().progress;
}

void SharedTimeline::count_loss(const HeldFrame& f) noexcept {
  if (IdStatsEntry* st = id_stats(f.frame.id)) ++st->dropped;
  ++header().bus_dropped;
  if (TimelineSlot* o = owner(f)) ++o->dropped;
  ++header().progress;
}

bool SharedTimeline::receives(const TimelineSlot& s, std::uint32_t sender,
                              const CanFrame& f) const noexcept {
  if (s.state.load(std::memory_order_relaxed) != SlotState::kActive || (s.flags & kHelloControl))
    return false;
  if (s.client_id == sender && !(s.flags & (kHelloReceiveOwn | kHelloObserver))) return false;
  if (s.flags & kHelloObserver) return true;
  if (f.flags & kFlagError) return (s.flags & kHelloReceiveErrors) != 0;
  return s.n_filters == 0 || any_match(s.filters, s.n_filters, f.id);
}

void SharedTimeline::deliver(TimelineSlot& s, const CanFrame& f, std::int64_t t_ns,
                             std::uint32_t flags) noexcept {
  ++s.rx_frames;
  const RxEntry e{f, t_ns, flags, static_cast<std::uint32_t>(s.overruns)};
  if (!s.rx.push(e)) {
    ++s.overruns;  // the receiver slept through more frames than its queue holds: counted
    return;
  }
  if ((s.flags & kHelloObserver) && s.rx.size() >= kObserverRingFill)
    ring(s.bell, &header().waking);
}

void SharedTimeline::wake(TimelineSlot& s) noexcept {
  s.blocked.store(0, std::memory_order_release);
  // It runs where it last waited, most likely: spinners there must make way.
  ring(s.bell, &header().waking);
}

void SharedTimeline::finish_transmission() noexcept {
  TimelineHeader& h = header();
  const HeldFrame done = h.wire;
  h.in_flight = 0;
  ++h.progress;
  if (done.delayed) return;  // dropped by a fault
  for (std::uint32_t i = 0; i < header().slots_used; ++i) {
    TimelineSlot& s = slot(i);
    if (!receives(s, done.client_id, done.frame)) continue;
    const bool wakes =
        s.participant() && s.blocked.load(std::memory_order_relaxed) != 0 && s.wake_on_frame != 0 &&
        (s.n_wake_filters == 0 || any_match(s.wake_filters, s.n_wake_filters, done.frame.id)) &&
        (s.n_quiet == 0 || s.client_id == done.client_id || !is_quiet(s, done.frame));
    deliver(s, done.frame, done.ready_ns,
            (wakes ? kRxWakes : 0u) | (s.client_id == done.client_id ? kRxOwn : 0u));
    if (wakes || (s.participant() && s.blocked.load(std::memory_order_relaxed) != 0 &&
                  s.rx.size() >= kParticipantRingFill))
      wake(s);
  }
}

void SharedTimeline::wake_due(std::int64_t now) noexcept {
  for (std::uint32_t i = 0; i < header().slots_used; ++i) {
    TimelineSlot& s = slot(i);
    if (s.participant() && s.blocked.load(std::memory_order_relaxed) != 0 && s.wake_ns <= now) {
      ++header().progress;
      wake(s);
    }
  }
}

std::int64_t SharedTimeline::next_event_ns() const noexcept {
  const TimelineHeader& h = header();
  std::int64_t t = kNever;
  const std::int64_t now = h.now_ns.load(std::memory_order_relaxed);
  if (h.in_flight) t = std::min(t, h.wire.ready_ns);
  // A held frame already due waits for the wire, whose end is the event (not a stall).
  for (std::uint32_t k = 0; k < h.n_held; ++k) {
    if (h.held[k].ready_ns > now || !h.in_flight) t = std::min(t, h.held[k].ready_ns);
  }
  t = std::min(t, next_fault_change_ns(h.faults, h.faults + h.n_faults, now));
  for (std::uint32_t i = 0; i < header().slots_used; ++i) {
    const TimelineSlot& s = slot(i);
    if (s.participant() && s.blocked.load(std::memory_order_relaxed) != 0)
      t = std::min(t, s.wake_ns);
  }
  return t;
}

bool SharedTimeline::advance() noexcept {
  TimelineHeader& h = header();
  bool started_now = false;
  if (!h.started && h.start_requested &&
      participant_count() >=
          static_cast<std::size_t>(std::max<std::int64_t>(h.expected_participants, 0))) {
    h.started = 1;
    started_now = true;
  }
  if (!h.started) return false;
  while (all_participants_blocked() && h.closed.load(std::memory_order_relaxed) == 0) {
    const std::uint64_t progress = h.progress;
    const std::int64_t before = h.now_ns.load(std::memory_order_relaxed);
    // Everyone has said what they do at this instant: arbitrate what was queued.
    try_start_transmission(before);
    const std::int64_t t = next_event_ns();
    if (t == kNever) {
      ring_observers();  // nothing will happen until a client acts: let them read it all
      return started_now;
    }
    const std::int64_t now = std::max(before, t);
    h.now_ns.store(now, std::memory_order_release);
    if (h.in_flight && h.wire.ready_ns <= now) finish_transmission();
    wake_due(now);
    if (now == before && h.progress == progress) {
      // An event that changes nothing would repeat forever: a bug. Say so once, and wait for
      // a client instead of spinning.
      if (!h.stalled)
        std::fprintf(stderr, "zenith-canbus: virtual time stalled at %lld ns\n",
                     static_cast<long long>(now));
      h.stalled = 1;
      return started_now;
    }
  }
  return started_now;
}

void SharedTimeline::ring_observers() noexcept {
  for (std::uint32_t i = 0; i < header().slots_used; ++i) {
    TimelineSlot& s = slot(i);
    if (s.state.load(std::memory_order_relaxed) == SlotState::kActive &&
        (s.flags & kHelloObserver) && !s.rx.empty())
      ring(s.bell, &header().waking);
  }
}

SimBusStatistics SharedTimeline::statistics() const {
  const TimelineHeader& h = header();
  SimBusStatistics out;
  for (const IdStatsEntry& e : h.standard_ids) {
    if (e.used) out.ids.push_back({e.id, e.frames, e.bits, e.dropped});
  }
  std::vector<SimBusStatistics::PerId> extended;
  for (const IdStatsEntry& e : h.extended_ids) {
    if (e.used) extended.push_back({e.id, e.frames, e.bits, e.dropped});
  }
  std::sort(extended.begin(), extended.end(),
            [](const auto& a, const auto& b) { return a.id < b.id; });
  out.ids.insert(out.ids.end(), extended.begin(), extended.end());
  std::vector<const TimelineSlot*> clients;
  for (std::uint32_t i = 0; i < header().slots_used; ++i) {
    if (slot(i).state.load(std::memory_order_relaxed) == SlotState::kActive)
      clients.push_back(&slot(i));
  }
  std::sort(clients.begin(), clients.end(), [](const TimelineSlot* a, const TimelineSlot* b) {
    return a->client_id < b->client_id;
  });
  for (const TimelineSlot* s : clients) {
    out.clients.push_back({std::string(s->name, strnlen(s->name, sizeof(s->name))), s->tx_frames,
                           s->rx_frames, s->dropped, s->overruns});
  }
  out.busy_ns = h.busy_ns;
  out.now_ns = h.now_ns.load(std::memory_order_relaxed);
  out.elapsed_ns = out.now_ns;
  out.dropped = h.bus_dropped;
  return out;
}

TimelineLock::TimelineLock(const SharedTimeline& t, std::uint32_t tag) noexcept
    : word_(t.header().lock) {
  locked_ = acquire(tag, kNever);
}

TimelineLock::TimelineLock(const SharedTimeline& t, std::uint32_t tag,
                           std::int64_t patience_ns) noexcept
    : word_(t.header().lock) {
  locked_ = acquire(tag, patience_ns);
}

bool TimelineLock::acquire(std::uint32_t tag, std::int64_t patience_ns) noexcept {
  const std::int64_t give_up = patience_ns == kNever ? kNever : monotonic_now_ns() + patience_ns;
  for (int i = 0;; ++i) {
    std::uint32_t expected = 0;
    if (word_.load(std::memory_order_relaxed) == 0 &&
        word_.compare_exchange_weak(expected, tag, std::memory_order_acquire,
                                    std::memory_order_relaxed))
      return true;
    // Holds last microseconds; a holder that lost its CPU is waited for without burning ours.
    if (i < 256) {
      cpu_relax();
      continue;
    }
    ::sched_yield();
    if (give_up != kNever && (i & 63) == 0 && monotonic_now_ns() >= give_up) return false;
  }
}

TimelineLock::~TimelineLock() {
  if (locked_) word_.store(0, std::memory_order_release);
}

bool force_release(const SharedTimeline& t, std::uint32_t tag) noexcept {
  std::uint32_t expected = tag;
  return t.header().lock.compare_exchange_strong(expected, 0, std::memory_order_release,
                                                 std::memory_order_relaxed);
}

}  // namespace zenith::can::sim
