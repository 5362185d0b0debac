#include "controller/tracking/conical_scan.hpp"

#include <cmath>

#include "controller/mutation/mutant.hpp"

namespace zenith::ctl::tracking {

ConicalScan::ConicalScan(const TrackingConfig& config) noexcept
    : radius_rad_(scan_radius_rad(config)),
      beamwidth_rad_(config.beamwidth_rad),
      curvature_(12.0),
      period_ns_(std::llround(config.scan_period_s * 1e9)),
      min_valid_fraction_(config.min_valid_fraction),
      correction_(config, config.scan_period_s) {}

void ConicalScan::reset(std::int64_t now_ns, const Vec2& correction_rad) noexcept {
  correction_.reset(now_ns, correction_rad);
  fit_.clear();
  cycles_ = 0;
  anchor_rad_ = correction_rad;
  estimate_rad_.setZero();
  period_start_ns_ = now_ns;
  estimates_ = 0;
}

void ConicalScan::step(const CycleSample& sample, TrackerOutputs& out) noexcept {
  while (sample.now_ns - period_start_ns_ >= period_ns_) {
    period_start_ns_ += period_ns_;
    end_period(period_start_ns_);
  }
  ++cycles_;
  if (sample.usable) {
    const Vec2 s = (sample.position_rad - anchor_rad_) / beamwidth_rad_;
    fit_.add(s, sample.level_dbm + curvature_ * s.squaredNorm());
  }
  const double phase_rad = 2.0 * kPi * static_cast<double>(sample.now_ns - period_start_ns_) /
                           static_cast<double>(period_ns_);
  const Vec2 correction = correction_.advance(sample.now_ns, sample.dt_s);
  out.correction_rad = correction;
  out.offset_rad = correction + radius_rad_ * Vec2(std::cos(phase_rad), std::sin(phase_rad));
  out.estimated_offset_rad = estimate_rad_;
  out.state = correction_.state(sample.now_ns);
  out.scan_phase_rad = phase_rad;
  out.estimates = estimates_;
}

void ConicalScan::end_period(std::int64_t now_ns) noexcept {
  // The TPDO comes with each SYNC: a period with too few usable levels is not trusted.
  if (static_cast<double>(fit_.count()) >= min_valid_fraction_ * static_cast<double>(cycles_)) {
    if (const auto slope = fit_.slope()) {
      Vec2 d_rad = *slope / (2.0 * curvature_) * beamwidth_rad_;
      if (mutant_active(Mutant::kScanDemodSign)) d_rad = -d_rad;
      estimate_rad_ = anchor_rad_ + d_rad - correction_.current();
      correction_.update(now_ns, anchor_rad_ + d_rad);
      ++estimates_;
    }
  }
  fit_.clear();
  cycles_ = 0;
  anchor_rad_ = correction_.current();
}

}  // namespace zenith::ctl::tracking
