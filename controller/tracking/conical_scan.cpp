#include "controller/tracking/conical_scan.hpp"

#include <cmath>

#include "controller/mutation/mutant.hpp"

namespace zenith::ctl::tracking {

ConicalScan::ConicalScan(const TrackingConfig& config) noexcept
    : radius_rad_(scan_radius_rad(config)),
      beamwidth_rad_(config.beamwidth_rad),
      curvature_(12.0),
      period_(config.scan_period_s, config.min_valid_fraction),
      correction_(config, config.scan_period_s),
      fade_(config, config.scan_period_s) {}

void ConicalScan::reset(std::int64_t now_ns, const Vec2& correction_rad) noexcept {
  correction_.reset(now_ns, correction_rad);
  fit_.clear();
  fade_.reset();
  period_.reset(now_ns);
  anchor_rad_ = correction_rad;
  estimate_rad_.setZero();
  estimates_ = 0;
}

void ConicalScan::step(const CycleSample& sample, TrackerOutputs& out) noexcept {
  while (period_.ended(sample.now_ns)) end_period(period_.start_ns());
  period_.count_cycle();
  if (sample.usable) {
    const Vec2 s = (sample.position_rad - anchor_rad_) / beamwidth_rad_;
    fade_.add(sample.level_dbm);
    fit_.add(s, sample.level_dbm + curvature_ * s.squaredNorm());
  }
  const double phase_rad = period_.phase_rad(sample.now_ns);
  correction_.advance(sample.now_ns, sample.dt_s);
  correction_.report(sample.now_ns, radius_rad_ * Vec2(std::cos(phase_rad), std::sin(phase_rad)),
                     phase_rad, estimate_rad_, estimates_, out);
}

void ConicalScan::end_period(std::int64_t now_ns) noexcept {
  if (const bool level_ok = fade_.accept(now_ns); level_ok && period_.enough(fit_.count())) {
    if (const auto slope = fit_.slope()) {
      Vec2 d_rad = *slope / (2.0 * curvature_) * beamwidth_rad_;
      if (mutant_active(Mutant::kScanDemodSign)) d_rad = -d_rad;
      estimate_rad_ = anchor_rad_ + d_rad - correction_.current();
      correction_.update(now_ns, anchor_rad_ + d_rad);
      ++estimates_;
    }
  }
  fit_.clear();
  anchor_rad_ = correction_.current();
}

}  // namespace zenith::ctl::tracking
