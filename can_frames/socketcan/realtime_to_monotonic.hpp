// Converts kernel receive timestamps (CLOCK_REALTIME) to the bus clock (CLOCK_MONOTONIC).
//
// Why: SocketCAN's software receive timestamps (SO_TIMESTAMPING / SO_TIMESTAMPNS) are taken
// with ktime_get_real(); the kernel offers no CLOCK_MONOTONIC receive timestamp for sockets.
//
// How: both clocks run from the same timekeeper at the same (NTP-disciplined) rate and differ
// by an offset that changes only when the wall clock is stepped (settimeofday, an NTP step,
// a leap second). The offset is measured by reading REALTIME between two MONOTONIC reads,
// keeping the narrowest of a few tries, and re-measured every refresh_interval_ns.
//
// Error: the measurement is good to half the read window (uncertainty_ns(), typically tens of
// ns). A wall-clock step shifts converted times by the step size until the next refresh
// (≤ refresh_interval_ns), and a frame stamped before a step but converted after it is off by
// the step; SocketCanBus bounds that by clamping to [previous frame, now].
#pragma once

#include <cstdint>

namespace zenith::can {

class RealtimeToMonotonic {
 public:
  static constexpr std::int64_t kDefaultRefreshIntervalNs = 100'000'000;  // 100 ms

  explicit RealtimeToMonotonic(
      std::int64_t refresh_interval_ns = kDefaultRefreshIntervalNs) noexcept;

  /// Re-measures the offset now.
  void refresh() noexcept;
  /// Re-measures if the last measurement is older than the refresh interval at `monotonic_now_ns`.
  void refresh_if_due(std::int64_t monotonic_now_ns) noexcept;

  std::int64_t to_monotonic_ns(std::int64_t realtime_ns) const noexcept {
    return realtime_ns + offset_ns_;
  }

  std::int64_t offset_ns() const noexcept { return offset_ns_; }  ///< monotonic − realtime
  std::int64_t uncertainty_ns() const noexcept { return uncertainty_ns_; }

 private:
  std::int64_t refresh_interval_ns_;
  std::int64_t offset_ns_ = 0;
  std::int64_t uncertainty_ns_ = 0;
  std::int64_t measured_at_ns_ = 0;  ///< monotonic
};

}  // namespace zenith::can
