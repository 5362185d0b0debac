#include "can_frames/bus/real_time_clock.hpp"

#include <cerrno>
#include <ctime>

namespace zenith::can {
namespace {

constexpr std::int64_t kNsPerSecond = 1'000'000'000;

}  // namespace

std::int64_t monotonic_now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
}

BusStatus RealTimeClock::sleep_until(std::int64_t t_ns) noexcept {
  if (t_ns <= monotonic_now_ns()) return BusStatus::kOk;  // also keeps negative times out
  timespec deadline{};
  deadline.tv_sec = static_cast<time_t>(t_ns / kNsPerSecond);
  deadline.tv_nsec = static_cast<long>(t_ns % kNsPerSecond);
  for (;;) {
    // Returns the error number rather than setting errno. With TIMER_ABSTIME, resuming after
    // EINTR needs no remaining-time arithmetic: the deadline stays the same.
    const int rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr);
    if (rc == 0) return BusStatus::kOk;
    if (rc != EINTR) return BusStatus::kError;
  }
}

}  // namespace zenith::can
