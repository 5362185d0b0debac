// Conical scan: the beam circles the scan centre c (the program track plus the correction) with
// radius a and period P; the level, paired with the MEASURED position of the beam at the
// level's time, is fitted over each period (docs/acu.md, "Tracking"):
//   L = L0 − k |s − d|²  ⇒  L + k|s|² = (L0 − k|d|²) + 2k s·d,
// a plane in s whose slope g gives the beacon's offset from the period's anchor, d = g / (2k),
// with k = 12/θ3dB² the main lobe's curvature (in radians, whatever the mount's lag did to the
// circle). The beacon's position anchor + d feeds the ScanCorrection.
#pragma once

#include <cstdint>

#include "controller/tracking/fade_guard.hpp"
#include "controller/tracking/level_fits.hpp"
#include "controller/tracking/scan_correction.hpp"
#include "controller/tracking/tracking_io.hpp"

namespace zenith::ctl::tracking {

class ConicalScan {
 public:
  explicit ConicalScan(const TrackingConfig& config) noexcept;

  void reset(std::int64_t now_ns, const Vec2& correction_rad) noexcept;
  /// One cycle: fills the outputs' offset, correction, estimate, state and phase.
  void step(const CycleSample& sample, TrackerOutputs& out) noexcept;

  double radius_rad() const noexcept { return radius_rad_; }

 private:
  void end_period(std::int64_t now_ns) noexcept;

  double radius_rad_;
  double beamwidth_rad_;
  double curvature_;  ///< k in dB per (beamwidth)², positions being fitted in beamwidths
  ScanPeriod period_;
  ScanCorrection correction_;
  PlaneFit fit_;
  FadeGuard fade_;
  Vec2 anchor_rad_ = Vec2::Zero();  ///< the correction at the period's start
  Vec2 estimate_rad_ = Vec2::Zero();
  std::uint32_t estimates_ = 0;
};

}  // namespace zenith::ctl::tracking
