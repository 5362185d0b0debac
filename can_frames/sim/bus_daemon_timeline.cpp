// The daemon's side of virtual time: it joins clients to the shared timeline and drops them
// from it, reads its statistics, and frees its lock from a client that died holding it.
#include <poll.h>

#include <cstdio>
#include <optional>

#include "can_frames/sim/bus_daemon.hpp"
#include "can_frames/sim/bus_daemon_client.hpp"

namespace zenith::can::sim {

void BusDaemon::lock_timeline(std::optional<TimelineLock>& lock) {
  for (;;) {
    lock.emplace(timeline_, kDaemonLockTag, 2'000'000);
    if (lock->locked()) return;
    lock.reset();
    // Held for milliseconds: by a client that died inside the scheduler? (Its hang-up may not
    // have been read yet; the daemon must not wait for it behind the lock.) What it was doing
    // there is lost, the bus's state may be off by that step: say so.
    const std::uint32_t tag = timeline_.header().lock.load(std::memory_order_acquire);
    if (tag == 0 || tag == kDaemonLockTag || tag < client_lock_tag(0)) continue;
    const auto it = clients_.find(tag - client_lock_tag(0));
    bool gone = it == clients_.end();
    if (!gone) {
      pollfd p{it->second->fd, POLLIN, 0};
      gone = ::poll(&p, 1, 0) > 0 && (p.revents & (POLLHUP | POLLERR)) != 0;
    }
    if (gone && force_release(timeline_, tag)) {
      std::fprintf(stderr,
                   "zenith-canbus: client '%s' died while advancing virtual time; the bus goes "
                   "on from where it left off\n",
                   it == clients_.end() ? "?" : it->second->name.c_str());
    }
  }
}

void BusDaemon::timeline_joined(Client& c, const WireMessage& hello) {
  std::optional<TimelineLock> lock;
  lock_timeline(lock);
  if (c.joining) {
    c.joining = false;
    --timeline_.header().joining;
  }
  if (c.flags & kHelloControl) {
    timeline_.advance();  // it held time while it was joining
    return;
  }
  c.slot = timeline_.join(c.id, hello);
  if (c.slot == kNoSlot) {
    WireMessage err;
    err.type = MsgType::kError;
    std::snprintf(err.name, sizeof(err.name), "the bus is full (%u clients)", kMaxSlots);
    send_message(c.fd, err, true);
    c.to_drop = true;
    c.drop_reason = "bus full";
    any_to_drop_ = true;
  }
  timeline_.advance();
}

void BusDaemon::timeline_left(Client& c) {
  // (A client that died inside the scheduler left the lock taken: lock_timeline releases it.)
  std::optional<TimelineLock> lock;
  lock_timeline(lock);
  if (c.joining) {
    c.joining = false;
    --timeline_.header().joining;
  }
  if (c.slot != kNoSlot) timeline_.leave(c.slot, c.id);
  c.slot = kNoSlot;
  timeline_.advance();
}

void BusDaemon::send_timeline_stats(Client& c) {
  SimBusStatistics s;
  {
    std::optional<TimelineLock> lock;
    lock_timeline(lock);
    s = timeline_.statistics();
  }
  queue_statistics(c, s);
}

}  // namespace zenith::can::sim
