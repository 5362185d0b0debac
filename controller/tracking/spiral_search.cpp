#include "controller/tracking/spiral_search.hpp"

#include <cmath>

namespace zenith::ctl::tracking {

SpiralSearch::SpiralSearch(const TrackingConfig& config) noexcept
    : pitch_rad_(config.search_pitch_fraction * config.beamwidth_rad),
      max_radius_rad_(config.search_radius_fraction * config.beamwidth_rad),
      speed_rad_s_(config.search_speed_rad_s) {}

void SpiralSearch::start(const Vec2& centre_rad) noexcept {
  centre_rad_ = best_rad_ = centre_rad;
  angle_rad_ = radius_rad_ = 0.0;
  found_ = false;
  best_level_dbm_ = 0.0;
}

Vec2 SpiralSearch::advance(const CycleSample& sample) noexcept {
  if (sample.usable && (!found_ || sample.level_dbm > best_level_dbm_)) {
    found_ = true;
    best_level_dbm_ = sample.level_dbm;
    best_rad_ = sample.position_rad;
  }
  const double b = pitch_rad_ / (2.0 * kPi);
  angle_rad_ += speed_rad_s_ * sample.dt_s / std::hypot(radius_rad_, b);
  radius_rad_ = b * angle_rad_;
  return centre_rad_ + radius_rad_ * Vec2(std::cos(angle_rad_), std::sin(angle_rad_));
}

bool SpiralSearch::best_at_edge() const noexcept {
  return found_ && (best_rad_ - centre_rad_).norm() > max_radius_rad_ - pitch_rad_;
}

}  // namespace zenith::ctl::tracking
