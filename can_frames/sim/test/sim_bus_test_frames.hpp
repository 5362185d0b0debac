// Frames and client options for the tests that run a real zenith-canbus.
#pragma once

#include <cstdint>

#include "can_frames/bus/bus.hpp"
#include "can_frames/bus/can_frame.hpp"

namespace zenith::can::sim::test {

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

}  // namespace zenith::can::sim::test
