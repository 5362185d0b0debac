// The daemon's side of what goes to the clients: their shared-memory rings (or, for control
// connections, the socket), frames starting on the real-time bus, and statistics.
#include <algorithm>
#include <atomic>
#include <cstdio>

#include "can_frames/sim/bus_daemon.hpp"
#include "can_frames/sim/bus_daemon_client.hpp"

namespace zenith::can::sim {
namespace {

// An observer (or anyone in real time) that falls this far behind loses frames (counted)
// rather than stalling the bus.
constexpr std::size_t kObserverOutboxLimit = 65536;

StatsRecord counts(std::uint8_t kind, std::uint64_t frames, std::uint64_t bits,
                   std::uint64_t dropped) {
  StatsRecord r{};
  r.kind = kind;
  r.frames = frames;
  r.bits = bits;
  r.dropped = dropped;
  return r;
}

}  // namespace

void BusDaemon::queue_to(Client& c, const WireMessage& m) {
  // (Frames come here in real time only.) A client that stops reading loses frames as a
  // kernel socket would, counted.
  if (c.has_channel() && c.outbox.empty()) {
    const RingWriter::Push r = c.channel.out.push(&m, wire_size(m));
    if (r == RingWriter::Push::kOk) {
      c.notify = true;
      return;
    }
    if (r == RingWriter::Push::kCorrupt) {
      c.to_drop = true;
      c.drop_reason = "corrupted its shared memory";
      any_to_drop_ = true;
      return;
    }
  }
  if (m.type == MsgType::kFrame && c.outbox.size() >= kObserverOutboxLimit) {
    ++c.overruns;
    return;
  }
  c.outbox.push_back(m);
  if (c.has_channel()) {
    // The client rings us when it has made room; notify_clients() pushes the rest.
    c.channel.header->backlog.store(1, std::memory_order_seq_cst);
    c.notify = true;
  } else {
    flush(c);
  }
}

void BusDaemon::flush(Client& c) {
  if (c.has_channel()) {
    while (!c.outbox.empty()) {
      const WireMessage& m = c.outbox.front();
      const RingWriter::Push r = c.channel.out.push(&m, wire_size(m));
      if (r != RingWriter::Push::kOk) return;  // still full: backlog stays set
      c.outbox.pop_front();
      c.notify = true;
    }
    c.channel.header->backlog.store(0, std::memory_order_relaxed);
    return;
  }
  // Control connections: one sendmmsg per batch of statistics records.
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

void BusDaemon::notify_clients() {
  for (auto& [id, c] : clients_) {
    if (!c->has_channel()) continue;
    if (!c->outbox.empty()) {
      std::atomic_thread_fence(std::memory_order_seq_cst);  // pairs with the client's drain
      flush(*c);
    }
    if (c->notify) {
      c->notify = false;
      ring_client(*c);
    }
  }
}

void BusDaemon::ring_client(Client& c) noexcept {
  ring(c.channel.header->client_bell, &bell_page_->waking);
}

bool BusDaemon::matches(const Client& c, const CanFrame& f) const {
  if (f.flags & kFlagError) return (c.flags & kHelloReceiveErrors) != 0;
  if (c.filters.empty()) return true;
  return std::any_of(c.filters.begin(), c.filters.end(), [&](const CanFilter& flt) {
    return (f.id & flt.mask) == (flt.id & flt.mask);
  });
}

bool BusDaemon::receives(const Client& c, std::uint32_t sender, const CanFrame& f) const {
  if (!c.hello_done || (c.flags & kHelloControl)) return false;
  if (c.id == sender && !(c.flags & (kHelloReceiveOwn | kHelloObserver))) return false;
  return (c.flags & kHelloObserver) || matches(c, f);
}

void BusDaemon::deliver(const CanFrame& frame, std::uint32_t sender, std::int64_t end_ns) {
  // The frame goes to its receivers as it starts, stamped with its end of transmission; each
  // receiver hands it out at that time (SimBus::receive). The end itself needs nobody to wake:
  // neither the daemon's timer nor a futex wake-up stands between the wire and the receiver.
  WireMessage m;
  m.type = MsgType::kFrame;
  m.frame = frame;
  m.t_ns = end_ns;
  for (auto& [id, c] : clients_) {
    if (!receives(*c, sender, frame)) continue;
    ++c->rx_frames;
    m.arg = static_cast<std::int64_t>(c->overruns);
    m.flags = c->id == sender ? kFrameOwn : 0;
    queue_to(*c, m);
  }
}

void BusDaemon::send_stats(Client& c) {
  SimBusStatistics s;
  bus_.add_statistics(s);
  for (const auto& [id, cl] : clients_) {
    if (cl->hello_done)
      s.clients.push_back({cl->name, cl->tx_frames, cl->rx_frames,
                           cl->dropped + bus_.dropped(cl->id), cl->overruns});
  }
  s.elapsed_ns = now_ns() - start_ns_;
  s.now_ns = now_ns();
  queue_statistics(c, s);
}

void BusDaemon::queue_statistics(Client& c, const SimBusStatistics& s) {
  WireMessage m;
  m.type = MsgType::kStats;
  for (const auto& id : s.ids) {
    m.stats = counts(0, id.frames, id.bits, id.dropped);
    m.stats.id = id.id;
    queue_to(c, m);
  }
  for (const auto& cl : s.clients) {
    // A client's record: frames sent, received (in `bits`), lost, overrun.
    m.stats = counts(1, cl.sent, cl.received, cl.dropped);
    m.stats.overruns = cl.overruns;
    std::snprintf(m.stats.name, sizeof(m.stats.name), "%s", cl.name.c_str());
    queue_to(c, m);
  }
  m.stats = {};
  m.stats.kind = 2;
  m.stats.busy_ns = s.busy_ns;
  m.stats.elapsed_ns = s.elapsed_ns;
  m.stats.dropped = s.dropped;
  queue_to(c, m);
  WireMessage end;
  end.type = MsgType::kStatsEnd;
  end.t_ns = s.now_ns;
  queue_to(c, end);
}

}  // namespace zenith::can::sim
