// The daemon's record of one connection (internal to the daemon's files, bus_daemon*.cpp).
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "can_frames/sim/bus_daemon.hpp"

namespace zenith::can::sim {

struct BusDaemon::Client {
  int fd = -1;
  std::uint32_t id = 0;
  std::string name;
  std::uint8_t flags = 0;
  bool hello_done = false;
  std::vector<CanFilter> filters;
  // Virtual time: its slot in the shared timeline (participants and observers), and whether it
  // is counted among the joining (it holds time until its HELLO).
  std::uint32_t slot = kNoSlot;
  bool joining = false;
  // Real time, participants and observers: the shared-memory channel (the socket then only
  // carries liveness). Control connections have none and use the socket.
  SharedMemory channel_memory;
  ChannelEnd channel;
  bool notify = false;   // its bell is to be rung after this round
  bool to_drop = false;  // said BYE, or broke the protocol: dropped after this round
  const char* drop_reason = "";
  // What the ring (or the socket) could not take yet, in order.
  std::deque<WireMessage> outbox;
  std::uint64_t tx_frames = 0, rx_frames = 0, overruns = 0, dropped = 0;

  bool has_channel() const { return channel.header != nullptr; }
  bool participant() const { return hello_done && !(flags & (kHelloObserver | kHelloControl)); }
};

}  // namespace zenith::can::sim
