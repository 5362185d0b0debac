// Cross scan: the beam sweeps along one tangent axis and then the other, a sine of amplitude w
// (mean loss = the scan-loss bound) around the scan centre. Each sweep's levels, against the
// MEASURED position along the axis, are fitted by a parabola in dB whose vertex is the beacon's
// offset along that axis (the curvature is fitted too, so a beamwidth error does not scale it);
// the across-axis loss is removed with the known curvature and the other axis's estimate d⊥,
// L + k (q − d⊥)². The vertex feeds the ScanCorrection for that axis.
#pragma once

#include <cstdint>

#include "controller/tracking/fade_guard.hpp"
#include "controller/tracking/level_fits.hpp"
#include "controller/tracking/scan_correction.hpp"
#include "controller/tracking/tracking_io.hpp"

namespace zenith::ctl::tracking {

class CrossScan {
 public:
  explicit CrossScan(const TrackingConfig& config) noexcept;

  void reset(std::int64_t now_ns, const Vec2& correction_rad) noexcept;
  void step(const CycleSample& sample, TrackerOutputs& out) noexcept;

 private:
  void end_sweep(std::int64_t now_ns) noexcept;

  double amplitude_rad_;
  double beamwidth_rad_;
  ScanPeriod sweep_;
  ScanCorrection correction_;
  ParabolaFit fit_;
  FadeGuard fade_;
  int axis_ = 0;  ///< 0: tangent x, 1: tangent y
  Vec2 anchor_rad_ = Vec2::Zero();
  Vec2 estimate_rad_ = Vec2::Zero();
  Vec2 beacon_rad_ = Vec2::Zero();  ///< each axis's last measured beacon position
  std::uint32_t estimates_ = 0;
};

}  // namespace zenith::ctl::tracking
