// A node's own oscillator against the bus clock, and periodic timers on it. A node with a drift
// of +p ppm measures every local duration D as D·(1 + p·1e-6) on the bus clock, so its timer
// instants are start + round(k·period·(1 + p·1e-6)) for k = 1, 2, ... Instants are computed from
// k, not accumulated, so rounding never adds up.
#pragma once

#include <cmath>
#include <cstdint>

namespace zenith::plant::canopen {

inline constexpr std::int64_t kNever = INT64_MAX;
inline constexpr std::int64_t kNsPerMs = 1'000'000;

class LocalClock {
 public:
  explicit LocalClock(double drift_ppm = 0.0) noexcept : drift_ppm_(drift_ppm) {}

  double drift_ppm() const noexcept { return drift_ppm_; }
  /// A duration measured by the node, in bus-clock nanoseconds (exact as long double).
  long double bus_duration(std::int64_t local_ns) const noexcept {
    return static_cast<long double>(local_ns) * (1.0e6L + static_cast<long double>(drift_ppm_)) /
           1.0e6L;
  }
  std::int64_t bus_duration_ns(std::int64_t local_ns) const noexcept {
    return std::llround(bus_duration(local_ns));
  }
  std::int64_t bus_ms_ns(std::uint32_t local_ms) const noexcept {
    return bus_duration_ns(static_cast<std::int64_t>(local_ms) * kNsPerMs);
  }

 private:
  double drift_ppm_;
};

/// Instants start + round(k·period) on a LocalClock, k = 1, 2, ...; stopped: next_ns() = kNever.
class PeriodicTimer {
 public:
  void start(std::int64_t start_ns, std::int64_t local_period_ns,
             const LocalClock& clock) noexcept {
    if (local_period_ns <= 0) {
      stop();
      return;
    }
    start_ns_ = start_ns;
    period_bus_ns_ = clock.bus_duration(local_period_ns);
    k_ = 1;
    update();
  }
  void stop() noexcept {
    k_ = 0;
    next_ns_ = kNever;
  }
  bool running() const noexcept { return k_ > 0; }
  std::int64_t next_ns() const noexcept { return next_ns_; }
  /// On to the following instant.
  void step() noexcept {
    if (!running()) return;
    ++k_;
    update();
  }

 private:
  void update() noexcept {
    next_ns_ = start_ns_ + std::llround(static_cast<long double>(k_) * period_bus_ns_);
  }

  std::int64_t start_ns_ = 0;
  long double period_bus_ns_ = 0;
  std::int64_t k_ = 0;
  std::int64_t next_ns_ = kNever;
};

}  // namespace zenith::plant::canopen
