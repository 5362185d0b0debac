// The correction the scans apply to the program track: a first-order filter on their estimates
// of the beacon's position (tangent plane at r), the filtered value reached by a ramp over one
// scan period so that the reference never steps; held without signal for the memory time, then
// decayed to zero (program track alone).
#pragma once

#include <cstdint>

#include "controller/kinematics/boresight.hpp"
#include "controller/tracking/tracking_io.hpp"

namespace zenith::ctl::tracking {

class ScanCorrection {
 public:
  /// estimate_period_s: time between estimates (scan period, sweep time).
  ScanCorrection(const TrackingConfig& config, double estimate_period_s) noexcept;

  /// Starts from `correction_rad` with no estimate.
  void reset(std::int64_t now_ns, const Vec2& correction_rad) noexcept;
  /// A new estimate of the beacon's position: filtered, then ramped to over the next period.
  void update(std::int64_t now_ns, const Vec2& beacon_rad) noexcept;
  /// Advances to now (the decay once the memory time has passed); returns the correction.
  Vec2 advance(std::int64_t now_ns, double dt_s) noexcept;

  Vec2 current() const noexcept { return current_rad_; }
  Vec2 target() const noexcept { return filtered_rad_; }
  TrackingState state(std::int64_t now_ns) const noexcept;

 private:
  double gain_;  ///< 1 − exp(−period / τ)
  std::int64_t ramp_ns_;
  std::int64_t memory_ns_;
  double decay_s_;
  Vec2 filtered_rad_ = Vec2::Zero();
  Vec2 ramp_from_rad_ = Vec2::Zero();
  Vec2 current_rad_ = Vec2::Zero();
  std::int64_t ramp_start_ns_ = 0;
  std::int64_t last_update_ns_ = 0;
  bool estimated_ = false;
};

}  // namespace zenith::ctl::tracking
