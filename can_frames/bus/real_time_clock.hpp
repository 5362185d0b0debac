// The bus clock in real time: CLOCK_MONOTONIC, shared by the SocketCAN backend and the
// built-in bus client in real-time mode. Absolute deadlines (TIMER_ABSTIME) so that a loop that
// sleeps until t0 + k·period does not accumulate the wake-up latency.
#pragma once

#include <cstdint>

#include "can_frames/bus/bus.hpp"

namespace zenith::can {

/// CLOCK_MONOTONIC in ns (never jumps: NTP slews it, steps of the wall clock do not reach it).
std::int64_t monotonic_now_ns() noexcept;

class RealTimeClock final : public Clock {
 public:
  std::int64_t now_ns() noexcept override { return monotonic_now_ns(); }

  /// clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME), resumed after signals, so it returns
  /// kOk no earlier than t_ns (at once when t_ns has passed). kError only if the kernel refuses
  /// the sleep (never for a valid time). Never kClosed: real time does not end.
  BusStatus sleep_until(std::int64_t t_ns) noexcept override;
};

}  // namespace zenith::can
