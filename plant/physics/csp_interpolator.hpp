// The CSP setpoint of a drive between SYNCs. Targets arrive once per SYNC (~10 ms) with the SYNC
// time at which the drive latches them. Like real CSP drives (linear interpolation, CiA 402
// interpolation time period 0x60C2), the drive moves its position demand linearly from the
// previous target to the newest one over one SYNC period, starting at the newest one's SYNC:
//
//   demand(t) = x_{k-1} + (x_k - x_{k-1}) clamp((t - t_k) / T, 0, 1),   T = t_k - t_{k-1}
//
// so the demand reaches x_k one period after it was latched (the one-period delay), and the
// velocity feed-forward is (x_k - x_{k-1}) / T while the ramp runs. T falls back to the nominal
// period when it is not plausible (the first target after a reset, or a gap > 2.5 periods). A
// late target (no new one by t_k + T) leaves the demand standing at x_k.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace zenith::plant {

struct PositionSetpoint {
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
};

class CspInterpolator {
 public:
  /// Throws std::invalid_argument unless nominal_period_ns > 0.
  explicit CspInterpolator(std::int64_t nominal_period_ns);

  /// Holds `position_rad` from now on and forgets queued targets (on enable, after a quick stop).
  void reset(double position_rad, std::int64_t now_ns) noexcept;
  /// Queues a target for its SYNC. Up to kQueue targets wait; beyond that the oldest waiting one
  /// is dropped (a real drive would only keep the last).
  void push(double target_rad, std::int64_t sync_ns) noexcept;
  /// The demand at t_ns (latches every queued target whose SYNC is at or before t_ns). Calls must
  /// come in non-decreasing time.
  PositionSetpoint at(std::int64_t t_ns) noexcept;

  double latched_target_rad() const noexcept { return current_rad_; }

  static constexpr std::size_t kQueue = 4;

 private:
  struct Pending {
    double target_rad;
    std::int64_t sync_ns;
  };
  PositionSetpoint at_latched(std::int64_t t_ns) const noexcept;

  std::int64_t nominal_period_ns_;
  std::array<Pending, kQueue> queue_{};
  std::size_t queued_ = 0;
  double previous_rad_ = 0.0;
  double current_rad_ = 0.0;
  std::int64_t current_ns_ = 0;
  std::int64_t period_ns_ = 0;
  bool current_is_sync_ = false;  // current_ns_ is a SYNC time (not a reset time)
};

}  // namespace zenith::plant
