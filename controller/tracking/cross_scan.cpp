#include "controller/tracking/cross_scan.hpp"

#include <cmath>

namespace zenith::ctl::tracking {

CrossScan::CrossScan(const TrackingConfig& config) noexcept
    : amplitude_rad_(sweep_amplitude_rad(config)),
      beamwidth_rad_(config.beamwidth_rad),
      sweep_(config.cross_axis_time_s, config.min_valid_fraction),
      correction_(config, config.cross_axis_time_s),
      fade_(config, config.cross_axis_time_s) {}

void CrossScan::reset(std::int64_t now_ns, const Vec2& correction_rad) noexcept {
  correction_.reset(now_ns, correction_rad);
  fit_.clear();
  fade_.reset();
  axis_ = 0;
  anchor_rad_ = beacon_rad_ = correction_rad;
  estimate_rad_.setZero();
  sweep_.reset(now_ns);
  estimates_ = 0;
}

void CrossScan::step(const CycleSample& sample, TrackerOutputs& out) noexcept {
  while (sweep_.ended(sample.now_ns)) end_sweep(sweep_.start_ns());
  sweep_.count_cycle();
  if (sample.usable) {
    // The across-axis part of the loss, k (q − d⊥)², removed with the other axis's estimate:
    // the correction ramping during the sweep moves q, and would bias the vertex otherwise.
    const Vec2 s = (sample.position_rad - anchor_rad_) / beamwidth_rad_;
    const int across = 1 - axis_;
    const double q = s(across) - (beacon_rad_(across) - anchor_rad_(across)) / beamwidth_rad_;
    fade_.add(sample.level_dbm);
    fit_.add(s(axis_), sample.level_dbm + 12.0 * q * q);
  }
  const double phase_rad = sweep_.phase_rad(sample.now_ns);
  correction_.advance(sample.now_ns, sample.dt_s);
  Vec2 sweep = Vec2::Zero();
  sweep(axis_) = amplitude_rad_ * std::sin(phase_rad);
  correction_.report(sample.now_ns, sweep, phase_rad, estimate_rad_, estimates_, out);
}

void CrossScan::end_sweep(std::int64_t now_ns) noexcept {
  if (const bool level_ok = fade_.accept(now_ns); level_ok && sweep_.enough(fit_.count())) {
    // A vertex beyond twice the sweep is an extrapolation, not a measurement.
    const auto peak = fit_.peak();
    if (peak && std::abs(*peak * beamwidth_rad_) <= 2.0 * amplitude_rad_) {
      beacon_rad_(axis_) = anchor_rad_(axis_) + *peak * beamwidth_rad_;
      estimate_rad_(axis_) = beacon_rad_(axis_) - correction_.current()(axis_);
      // The other axis's filtered value stays as it is.
      Vec2 update_rad = correction_.target();
      update_rad(axis_) = beacon_rad_(axis_);
      correction_.update(now_ns, update_rad);
      ++estimates_;
    }
  }
  fit_.clear();
  axis_ = 1 - axis_;
  anchor_rad_ = correction_.current();
}

}  // namespace zenith::ctl::tracking
