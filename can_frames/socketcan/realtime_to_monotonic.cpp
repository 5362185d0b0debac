#include "can_frames/socketcan/realtime_to_monotonic.hpp"

#include <ctime>
#include <limits>

namespace zenith::can {
namespace {

std::int64_t read_ns(clockid_t clock) noexcept {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace

RealtimeToMonotonic::RealtimeToMonotonic(std::int64_t refresh_interval_ns) noexcept
    : refresh_interval_ns_(refresh_interval_ns) {
  refresh();
}

void RealtimeToMonotonic::refresh() noexcept {
  // Three tries: a preemption inside one sandwich widens only that one.
  std::int64_t best_window_ns = std::numeric_limits<std::int64_t>::max();
  for (int i = 0; i < 3; ++i) {
    const std::int64_t mono_before = read_ns(CLOCK_MONOTONIC);
    const std::int64_t real = read_ns(CLOCK_REALTIME);
    const std::int64_t mono_after = read_ns(CLOCK_MONOTONIC);
    const std::int64_t window_ns = mono_after - mono_before;
    if (window_ns < best_window_ns) {
      best_window_ns = window_ns;
      offset_ns_ = mono_before + window_ns / 2 - real;
      uncertainty_ns_ = window_ns / 2 + 1;
      measured_at_ns_ = mono_after;
    }
  }
}

void RealtimeToMonotonic::refresh_if_due(std::int64_t monotonic_now_ns) noexcept {
  if (monotonic_now_ns - measured_at_ns_ >= refresh_interval_ns_) refresh();
}

}  // namespace zenith::can
