// Step track's search for the main lobe: an Archimedean spiral ρ = b·θ, b = pitch/2π, around a
// centre, travelled at a constant speed v (dθ/dt = v / √(ρ² + b²)) out to radius R. A pitch under
// θ3dB passes within half a beamwidth of every point, so the main lobe shows above −3 dB. The
// best level's MEASURED position is kept; a best on the outer turn means the level only rose
// outwards: the peak lies beyond, and the caller re-centres there.
#pragma once

#include <cstdint>

#include "controller/kinematics/boresight.hpp"
#include "controller/tracking/tracking_io.hpp"

namespace zenith::ctl::tracking {

class SpiralSearch {
 public:
  explicit SpiralSearch(const TrackingConfig& config) noexcept;

  void start(const Vec2& centre_rad) noexcept;
  /// One cycle along the spiral; returns the position to command.
  Vec2 advance(const CycleSample& sample) noexcept;

  bool done() const noexcept { return radius_rad_ > max_radius_rad_; }
  bool found() const noexcept { return found_; }
  Vec2 best_rad() const noexcept { return best_rad_; }
  double best_level_dbm() const noexcept { return best_level_dbm_; }
  /// The best on the outer turn: the level only rose outwards.
  bool best_at_edge() const noexcept;

 private:
  double pitch_rad_;
  double max_radius_rad_;
  double speed_rad_s_;
  Vec2 centre_rad_ = Vec2::Zero();
  double angle_rad_ = 0.0;
  double radius_rad_ = 0.0;
  bool found_ = false;
  Vec2 best_rad_ = Vec2::Zero();
  double best_level_dbm_ = 0.0;
};

}  // namespace zenith::ctl::tracking
