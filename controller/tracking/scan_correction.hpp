// The correction the scans apply to the program track: a first-order filter on their estimates
// of the beacon's position (tangent plane at r), the filtered value reached by a ramp over one
// scan period so that the reference never steps; held without signal for the memory time, then
// decayed to zero (program track alone).
#pragma once

#include <cstdint>

#include "controller/kinematics/boresight.hpp"
#include "controller/tracking/tracking_io.hpp"

namespace zenith::ctl::tracking {

/// The whole periods of a scan (a circle, a sweep): the current one's start and phase, and
/// whether a period that ended had enough usable levels (the TPDO comes with each SYNC).
class ScanPeriod {
 public:
  ScanPeriod(double period_s, double min_valid_fraction) noexcept;

  void reset(std::int64_t now_ns) noexcept;
  /// True once for each period boundary at or before now (call until false), the next period
  /// then current.
  bool ended(std::int64_t now_ns) noexcept;
  /// Counts this cycle in the current period.
  void count_cycle() noexcept { ++cycles_; }
  /// Whether `usable` levels were enough for the period that just ended.
  bool enough(std::size_t usable) const noexcept;
  std::int64_t start_ns() const noexcept { return start_ns_; }
  double phase_rad(std::int64_t now_ns) const noexcept;

 private:
  std::int64_t period_ns_;
  double min_valid_fraction_;
  std::int64_t start_ns_ = 0;
  std::int64_t cycles_ = 0;
  std::int64_t ended_cycles_ = 0;
};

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

  /// The outputs of a cycle: the correction, plus the scan's own motion for the offset.
  void report(std::int64_t now_ns, const Vec2& scan_rad, double phase_rad, const Vec2& estimate_rad,
              std::uint32_t estimates, TrackerOutputs& out) const noexcept;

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
