// Frames and client options for the tests that run a real zenith-canbus.
#pragma once

#include <cstdint>

#include "can_frames/bus/bus.hpp"
#include "can_frames/bus/can_frame.hpp"
#include "can_frames/sim/wire_protocol.hpp"

namespace zenith::can::sim::test {

inline constexpr std::int64_t kMs = 1'000'000;

/// A one-byte frame.
inline CanFrame frame(std::uint32_t id, std::uint8_t byte) {
  CanFrame f;
  f.id = id;
  f.len = 1;
  f.data[0] = byte;
  return f;
}

inline BusOptions named(const char* name, bool own = false) {
  BusOptions o;
  o.client_name = name;
  o.receive_own_frames = own;
  return o;
}

/// A babbling node sending `id` (8 bytes of 0xAA) back to back in [start_ns, end_ns): nothing
/// above it wins meanwhile.
inline FaultRule babbling(std::uint32_t id, std::int64_t start_ns, std::int64_t end_ns) {
  FaultRule b{};
  b.action = FaultAction::kBabble;
  b.start_ns = start_ns;
  b.end_ns = end_ns;
  b.frame = frame(id, 0xAA);
  b.frame.len = 8;
  return b;
}

}  // namespace zenith::can::sim::test
