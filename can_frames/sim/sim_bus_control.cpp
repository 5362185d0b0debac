// SimBusControl: the control connection to the built-in bus (start, faults, statistics,
// shutdown).
#include <poll.h>
#include <unistd.h>

#include <fmt/format.h>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <utility>

#include "can_frames/sim/sim_bus.hpp"

namespace zenith::can::sim {

SimBusControl::SimBusControl(const std::string& socket_path) : path_(socket_path) {
  WireMessage hello;
  hello.type = MsgType::kHello;
  hello.arg = kProtocolVersion;
  hello.flags = kHelloControl;
  std::snprintf(hello.name, sizeof(hello.name), "control");
  WireMessage welcome;
  int fds[2] = {-1, -1};
  std::size_t nfds = 0;
  fd_ = connect_to_daemon(socket_path, hello, welcome, fds, 2, nfds);
  try {
    if (nfds >= 1)
      bell_memory_ =
          SharedMemory::map(std::exchange(fds[0], -1), sizeof(BellPage), "sim:" + socket_path);
    if (nfds >= 2 && (welcome.arg & 1) != 0) {
      timeline_memory_ = SharedMemory::map(std::exchange(fds[1], -1), SharedTimeline::bytes(),
                                           "sim:" + socket_path, false);
      timeline_ = SharedTimeline::attach(timeline_memory_.data(), timeline_memory_.size(),
                                         "sim:" + socket_path);
      client_id_ = static_cast<std::uint32_t>(welcome.arg >> 32);
    }
  } catch (...) {
    for (const int fd : fds) {
      if (fd >= 0) ::close(fd);
    }
    ::close(fd_);
    throw;
  }
  for (const int fd : fds) {
    if (fd >= 0) ::close(fd);  // any the daemon sent beyond what was mapped
  }
}

SimBusControl::~SimBusControl() {
  if (fd_ >= 0) ::close(fd_);
}

void SimBusControl::send(const WireMessage& m) {
  if (const int e = send_message(fd_, m, false); e != 0) {
    throw BusError(fmt::format("sim:{}: control: {}", path_, std::strerror(e)));
  }
  // The daemon waits on its bell, not on our socket: say that a message waits there.
  if (bell_memory_.data()) {
    auto* page = static_cast<BellPage*>(bell_memory_.data());
    page->bell.hint.store(1, std::memory_order_seq_cst);
    ring(page->bell, &page->waking);
  }
}

void SimBusControl::start(int expected_participants) {
  if (timeline_.valid()) {
    const TimelineLock lock(timeline_, client_lock_tag(client_id_));
    timeline_.request_start(expected_participants);
    timeline_.advance();
    return;
  }
  WireMessage m;
  m.type = MsgType::kStart;
  m.arg = expected_participants;
  send(m);
}

void SimBusControl::add_fault(const FaultRule& rule) {
  if (const std::string why = fault_rule_error(rule); !why.empty())
    throw BusError(fmt::format("sim:{}: {}", path_, why));
  if (timeline_.valid()) {
    // In step with the participants: a rule added by one (the plant's fault timeline) acts
    // from its next block on, whatever the daemon is doing.
    const TimelineLock lock(timeline_, client_lock_tag(client_id_));
    if (!timeline_.add_fault(rule))
      throw BusError(fmt::format("sim:{}: more than {} fault rules", path_, kMaxFaultRules));
    return;
  }
  WireMessage m;
  m.type = MsgType::kFaultAdd;
  m.fault = rule;
  send(m);
}

void SimBusControl::clear_faults() {
  if (timeline_.valid()) {
    const TimelineLock lock(timeline_, client_lock_tag(client_id_));
    timeline_.clear_faults();
    return;
  }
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
  if (timeline_.valid()) {
    pollfd p{fd_, POLLIN, 0};
    if (timeline_.header().closed.load(std::memory_order_acquire) != 0 ||
        (::poll(&p, 1, 0) > 0 && (p.revents & (POLLIN | POLLHUP | POLLERR)) != 0))
      throw BusError(fmt::format("sim:{}: statistics: the bus has gone", path_));
    const TimelineLock lock(timeline_, client_lock_tag(client_id_));
    return timeline_.statistics();
  }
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
