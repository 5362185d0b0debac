// The real-time bus (real_time_bus.hpp): arbitration by the bus's arbiter, transmissions,
// faults and statistics, with time driven by the clients' send stamps.
#include "can_frames/sim/real_time_bus.hpp"

#include <algorithm>
#include <limits>

#include "can_frames/sim/bus_arbiter.hpp"

namespace zenith::can::sim {
namespace {

constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();

}  // namespace

void RealTimeBus::join(std::uint32_t client, std::string name) {
  senders_[client].name = std::move(name);
}

void RealTimeBus::leave(std::uint32_t client) {
  auto it = senders_.find(client);
  if (it == senders_.end()) return;
  for (const Pending& p : it->second.queue) held_.push_back(p);
  senders_.erase(it);
}

RealTimeBus::Sender* RealTimeBus::sender(std::uint32_t client) {
  auto it = senders_.find(client);
  return it == senders_.end() ? nullptr : &it->second;
}

void RealTimeBus::send(std::uint32_t client, const CanFrame& frame, std::int64_t ready_ns) {
  if (Sender* s = sender(client)) s->queue.push_back({frame, client, ready_ns, false});
}

std::size_t RealTimeBus::queued(std::uint32_t client) const {
  auto it = senders_.find(client);
  return it == senders_.end() ? 0 : it->second.queue.size();
}

std::vector<CanFrame> RealTimeBus::abort(std::uint32_t client) {
  std::vector<CanFrame> out;
  if (Sender* s = sender(client)) {
    for (const Pending& p : s->queue) out.push_back(p.frame);
    s->queue.clear();
  }
  return out;
}

std::uint64_t RealTimeBus::dropped(std::uint32_t client) const {
  auto it = senders_.find(client);
  return it == senders_.end() ? 0 : it->second.dropped;
}

void RealTimeBus::count_loss(const Pending& p, Sender* owner) {
  ++id_stats_[p.frame.id].dropped;
  ++bus_dropped_;
  if (owner) ++owner->dropped;
}

void RealTimeBus::try_start_transmission(std::int64_t now, const Deliver& deliver) {
  if (wire_end_ns_) return;
  BusArbiter arbiter(faults_, now, bitrate_bps_);
  if (const auto ef = arbiter.take_error_frame()) {
    wire_end_ns_ = now + ef->duration_ns;
    deliver(ef->frame, 0, *wire_end_ns_);
    busy_ns_ += ef->duration_ns;
    return;
  }
  // The leading candidate: a sender's oldest frame, or a held one (its index).
  Sender* best_sender = nullptr;
  std::optional<std::size_t> best_held;
  for (auto& [id, s] : senders_) {
    if (s.queue.empty()) continue;
    const Pending& p = s.queue.front();
    const BusArbiter::Offer offer = arbiter.offer({p.frame, p.ready_ns, p.client, s.name});
    if (offer == BusArbiter::Offer::kLost) {
      // The controllers are bus-off: what they send now is lost, and counted.
      for (const Pending& q : s.queue) count_loss(q, &s);
      s.queue.clear();
    }
    if (offer == BusArbiter::Offer::kLeads) best_sender = &s;
  }
  for (auto it = held_.begin(); it != held_.end();) {
    Sender* owner = sender(it->client);
    const BusArbiter::Offer offer =
        arbiter.offer({it->frame, it->ready_ns, it->client,
                       owner ? std::string_view(owner->name) : std::string_view(), it->delayed});
    if (offer == BusArbiter::Offer::kLost) {
      // Delayed frames coming due now are lost as well.
      count_loss(*it, owner);
      it = held_.erase(it);
      continue;
    }
    if (offer == BusArbiter::Offer::kLeads) best_held = it - held_.begin();
    ++it;
  }
  const BusDecision d = arbiter.decide(!senders_.empty());
  if (d.outcome == BusDecision::Outcome::kIdle) return;
  Pending chosen{d.transmission.frame, 0, now, false};
  if (d.babble) {
    // The babbling node's frames are not anybody's; they occupy the bus.
  } else if (best_held) {
    chosen.client = held_[*best_held].client;
    held_.erase(held_.begin() + static_cast<std::ptrdiff_t>(*best_held));
  } else {
    chosen.client = best_sender->queue.front().client;
    best_sender->queue.pop_front();
  }
  if (d.outcome == BusDecision::Outcome::kHold) {
    chosen.delayed = true;
    chosen.ready_ns = d.hold_until_ns;
    held_.push_back(chosen);
    try_start_transmission(now, deliver);  // the bus is free for somebody else
    return;
  }
  const BusTransmission& tx = d.transmission;
  wire_end_ns_ = now + tx.duration_ns;
  if (!tx.drop) deliver(tx.frame, chosen.client, *wire_end_ns_);
  busy_ns_ += tx.duration_ns;
  IdStats& s = id_stats_[tx.frame.id];
  ++s.frames;
  s.bits += static_cast<std::uint64_t>(tx.bits);
  if (tx.drop) {
    ++s.dropped;
    ++bus_dropped_;
  }
}

std::int64_t RealTimeBus::next_event_ns(std::int64_t now) const {
  std::int64_t t = kNever;
  // The end of a transmission matters only to what waits for the wire: its frame reached the
  // receivers when it started.
  if (wire_end_ns_ && earliest_ready_ns() <= *wire_end_ns_) t = std::min(t, *wire_end_ns_);
  // A held frame already due waits for the wire, whose end is the event.
  for (const Pending& p : held_) {
    if (p.ready_ns > now || !wire_end_ns_) t = std::min(t, p.ready_ns);
  }
  return std::min(t, next_fault_change_ns(faults_.begin(), faults_.end(), now));
}

std::int64_t RealTimeBus::earliest_ready_ns() const {
  std::int64_t t = kNever;
  for (const auto& [id, s] : senders_) {
    if (!s.queue.empty()) t = std::min(t, s.queue.front().ready_ns);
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

void RealTimeBus::advance(std::int64_t now, const Deliver& deliver) {
  for (;;) {
    if (wire_end_ns_) {
      if (*wire_end_ns_ > now) return;
      bus_free_ns_ = *wire_end_ns_;
      wire_end_ns_.reset();  // delivered when it started
    }
    // The bus has been free since bus_free_ns_. Clients stamp their sends, so the next frame
    // starts when it was sent (or when the bus freed), not when the daemon got round to it;
    // frames sent back to back stay back to back.
    const std::int64_t t = std::clamp(earliest_ready_ns(), bus_free_ns_, now);
    try_start_transmission(t, deliver);
    if (!wire_end_ns_ && t < now) try_start_transmission(now, deliver);
    if (!wire_end_ns_) return;
  }
}

void RealTimeBus::add_statistics(SimBusStatistics& s) const {
  for (const auto& [id, st] : id_stats_) s.ids.push_back({id, st.frames, st.bits, st.dropped});
  s.busy_ns = busy_ns_;
  s.dropped = bus_dropped_;
}

}  // namespace zenith::can::sim
