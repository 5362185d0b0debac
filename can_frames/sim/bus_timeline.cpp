// The real-time bus: arbitration, transmissions, faults, statistics, with time driven by the
// clients' send stamps. (Virtual time has the same rules, over the shared arena:
// shared_timeline.cpp.)
#include <algorithm>
#include <cstdio>
#include <limits>

#include <fmt/format.h>

#include "can_frames/sim/bus_daemon.hpp"
#include "can_frames/sim/bus_daemon_client.hpp"
#include "can_frames/sim/frame_timing.hpp"

namespace zenith::can::sim {
namespace {

constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();

}  // namespace

std::size_t BusDaemon::participant_count() const {
  return static_cast<std::size_t>(std::count_if(
      clients_.begin(), clients_.end(), [](const auto& kv) { return kv.second->participant(); }));
}

bool BusDaemon::matches(const Client& c, const CanFrame& f) const {
  if (f.flags & kFlagError) return (c.flags & kHelloReceiveErrors) != 0;
  if (c.filters.empty()) return true;
  return std::any_of(c.filters.begin(), c.filters.end(), [&](const CanFilter& flt) {
    return (f.id & flt.mask) == (flt.id & flt.mask);
  });
}

void BusDaemon::try_start_transmission(std::int64_t now) {
  if (in_flight_ || !started_) return;
  // Candidates: each client's oldest frame, delayed frames now due, a babbling node, and an
  // error frame whose time has come.
  if (take_due_error_frame(faults_.begin(), faults_.end(), now)) {
    const CanFrame ef = bus_error_frame();
    const std::int64_t duration = bits_to_ns(frame_bits(ef), options_.bitrate_bps);
    in_flight_ = InFlight{ef, 0, now + duration, false};
    deliver(*in_flight_);
    busy_ns_ += duration;
    return;
  }
  bool bus_off = false;
  for (const ActiveFault& active : faults_) {
    const FaultRule& f = active.rule;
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
  if (bus_off) {
    // Delayed frames coming due now are lost as well (time used to stand still at their ready
    // time: next_event_ns() kept returning it).
    for (auto it = held_.begin(); it != held_.end();) {
      if (it->ready_ns > now) {
        ++it;
        continue;
      }
      ++id_stats_[it->frame.id].dropped;
      ++bus_dropped_;
      if (auto owner = clients_.find(it->client); owner != clients_.end()) ++owner->second->dropped;
      it = held_.erase(it);
    }
    return;
  }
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
  for (const ActiveFault& active : faults_) {
    const FaultRule& f = active.rule;
    if (f.action == FaultAction::kBabble && f.start_ns <= now && now < f.end_ns &&
        participant_count() > 0) {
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
  const FrameFaults faults =
      apply_frame_faults(faults_.begin(), faults_.end(), chosen.frame, now, chosen.delayed);
  if (faults.delay_ns >= 0) {
    chosen.delayed = true;
    chosen.ready_ns = now + faults.delay_ns;
    held_.push_back(chosen);
    try_start_transmission(now);  // the bus is free for somebody else
    return;
  }
  const bool drop = faults.drop;
  const int bits = frame_bits(chosen.frame);
  const std::int64_t duration = bits_to_ns(bits, options_.bitrate_bps);
  in_flight_ = InFlight{chosen.frame, chosen.client, now + duration, drop};
  if (!drop) deliver(*in_flight_);
  busy_ns_ += duration;
  IdStats& s = id_stats_[chosen.frame.id];
  ++s.frames;
  s.bits += static_cast<std::uint64_t>(bits);
  if (drop) {
    ++s.dropped;
    ++bus_dropped_;
  }
}

bool BusDaemon::receives(const Client& c, std::uint32_t sender, const CanFrame& f) const {
  if (!c.hello_done || (c.flags & kHelloControl)) return false;
  if (c.id == sender && !(c.flags & (kHelloReceiveOwn | kHelloObserver))) return false;
  return (c.flags & kHelloObserver) || matches(c, f);
}

void BusDaemon::deliver(const InFlight& t) {
  // The frame goes to its receivers as it starts, stamped with its end of transmission; each
  // receiver hands it out at that time (SimBus::receive). The end itself needs nobody to wake:
  // neither the daemon's timer nor a futex wake-up stands between the wire and the receiver.
  WireMessage m;
  m.type = MsgType::kFrame;
  m.frame = t.frame;
  m.t_ns = t.end_ns;
  for (auto& [id, c] : clients_) {
    if (!receives(*c, t.client, t.frame)) continue;
    ++c->rx_frames;
    m.arg = static_cast<std::int64_t>(c->overruns);
    m.flags = c->id == t.client ? kFrameOwn : 0;
    queue_to(*c, m);
  }
}

std::int64_t BusDaemon::next_event_ns() const {
  std::int64_t t = kNever;
  const std::int64_t now = now_ns();
  // The end of a transmission matters only to what waits for the wire: its frame reached the
  // receivers when it started.
  if (in_flight_ && earliest_ready_ns() <= in_flight_->end_ns) t = std::min(t, in_flight_->end_ns);
  // A held frame already due waits for the wire, whose end is the event.
  for (const Pending& p : held_) {
    if (p.ready_ns > now || !in_flight_) t = std::min(t, p.ready_ns);
  }
  return std::min(t, next_fault_change_ns(faults_.begin(), faults_.end(), now));
}

std::int64_t BusDaemon::earliest_ready_ns() const {
  std::int64_t t = kNever;
  for (const auto& [id, c] : clients_) {
    if (!c->tx_queue.empty()) t = std::min(t, c->tx_queue.front().ready_ns);
  }
  for (const Pending& p : held_) t = std::min(t, p.ready_ns);
  for (const ActiveFault& active : faults_) {
    const FaultRule& f = active.rule;
    if ((f.action == FaultAction::kBabble && f.end_ns > bus_free_ns_) ||
        (f.action == FaultAction::kErrorFrame && !active.error_frame_done))
      t = std::min(t, f.start_ns);
  }
  return t;
}

void BusDaemon::advance_real_time(std::int64_t now) {
  for (;;) {
    if (in_flight_) {
      if (in_flight_->end_ns > now) return;
      bus_free_ns_ = in_flight_->end_ns;
      in_flight_.reset();  // delivered when it started
    }
    // The bus has been free since bus_free_ns_. Clients stamp their sends, so the next frame
    // starts when it was sent (or when the bus freed), not when the daemon got round to it;
    // frames sent back to back stay back to back.
    const std::int64_t t = std::clamp(earliest_ready_ns(), bus_free_ns_, now);
    try_start_transmission(t);
    if (!in_flight_ && t < now) try_start_transmission(now);
    if (!in_flight_) return;
  }
}

void BusDaemon::send_stats(Client& c) {
  SimBusStatistics s;
  for (const auto& [id, st] : id_stats_) s.ids.push_back({id, st.frames, st.bits, st.dropped});
  for (const auto& [id, cl] : clients_) {
    if (cl->hello_done)
      s.clients.push_back({cl->name, cl->tx_frames, cl->rx_frames, cl->dropped, cl->overruns});
  }
  s.busy_ns = busy_ns_;
  s.elapsed_ns = now_ns() - start_ns_;
  s.dropped = bus_dropped_;
  s.now_ns = now_ns();
  queue_statistics(c, s);
}

void BusDaemon::queue_statistics(Client& c, const SimBusStatistics& s) {
  WireMessage m;
  m.type = MsgType::kStats;
  for (const auto& id : s.ids) {
    m.stats = {};
    m.stats.kind = 0;
    m.stats.id = id.id;
    m.stats.frames = id.frames;
    m.stats.bits = id.bits;
    m.stats.dropped = id.dropped;
    queue_to(c, m);
  }
  for (const auto& cl : s.clients) {
    m.stats = {};
    m.stats.kind = 1;
    m.stats.frames = cl.sent;
    m.stats.bits = cl.received;
    m.stats.dropped = cl.dropped;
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
