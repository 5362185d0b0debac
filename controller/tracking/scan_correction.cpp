#include "controller/tracking/scan_correction.hpp"

#include <algorithm>
#include <cmath>

namespace zenith::ctl::tracking {

ScanPeriod::ScanPeriod(double period_s, double min_valid_fraction) noexcept
    : period_ns_(std::max<std::int64_t>(1, std::llround(period_s * 1e9))),
      min_valid_fraction_(min_valid_fraction) {}

void ScanPeriod::reset(std::int64_t now_ns) noexcept {
  start_ns_ = now_ns;
  cycles_ = ended_cycles_ = 0;
}

bool ScanPeriod::ended(std::int64_t now_ns) noexcept {
  if (now_ns - start_ns_ < period_ns_) return false;
  start_ns_ += period_ns_;
  ended_cycles_ = cycles_;
  cycles_ = 0;
  return true;
}

bool ScanPeriod::enough(std::size_t usable) const noexcept {
  return ended_cycles_ > 0 &&
         static_cast<double>(usable) >= min_valid_fraction_ * static_cast<double>(ended_cycles_);
}

double ScanPeriod::phase_rad(std::int64_t now_ns) const noexcept {
  return 2.0 * kPi * static_cast<double>(now_ns - start_ns_) / static_cast<double>(period_ns_);
}

ScanCorrection::ScanCorrection(const TrackingConfig& config, double estimate_period_s) noexcept
    : gain_(1.0 - std::exp(-estimate_period_s / config.correction_filter_s)),
      ramp_ns_(std::max<std::int64_t>(1, std::llround(estimate_period_s * 1e9))),
      memory_ns_(std::llround(config.scan_memory_time_s * 1e9)),
      decay_s_(config.correction_decay_s) {}

void ScanCorrection::reset(std::int64_t now_ns, const Vec2& correction_rad) noexcept {
  filtered_rad_ = ramp_from_rad_ = current_rad_ = correction_rad;
  ramp_start_ns_ = last_update_ns_ = now_ns;
  // A correction handed over from another mode is held and decays like an estimated one.
  estimated_ = !correction_rad.isZero();
}

void ScanCorrection::update(std::int64_t now_ns, const Vec2& beacon_rad) noexcept {
  filtered_rad_ += gain_ * (beacon_rad - filtered_rad_);
  ramp_from_rad_ = current_rad_;
  ramp_start_ns_ = last_update_ns_ = now_ns;
  estimated_ = true;
}

Vec2 ScanCorrection::advance(std::int64_t now_ns, double dt_s) noexcept {
  if (estimated_ && now_ns - last_update_ns_ > memory_ns_) {
    // Without signal for too long: the target, and where the ramp starts, decay together.
    const double keep = std::exp(-dt_s / decay_s_);
    filtered_rad_ *= keep;
    ramp_from_rad_ *= keep;
  }
  const double w = std::clamp(
      static_cast<double>(now_ns - ramp_start_ns_) / static_cast<double>(ramp_ns_), 0.0, 1.0);
  current_rad_ = ramp_from_rad_ + w * (filtered_rad_ - ramp_from_rad_);
  return current_rad_;
}

void ScanCorrection::report(std::int64_t now_ns, const Vec2& scan_rad, double phase_rad,
                            const Vec2& estimate_rad, std::uint32_t estimates,
                            TrackerOutputs& out) const noexcept {
  out.correction_rad = current_rad_;
  out.offset_rad = current_rad_ + scan_rad;
  out.estimated_offset_rad = estimate_rad;
  out.state = state(now_ns);
  out.scan_phase_rad = phase_rad;
  out.estimates = estimates;
}

TrackingState ScanCorrection::state(std::int64_t now_ns) const noexcept {
  if (!estimated_) return TrackingState::kAcquiring;
  const std::int64_t since_ns = now_ns - last_update_ns_;
  if (since_ns > memory_ns_) return TrackingState::kDecaying;
  if (since_ns > 2 * ramp_ns_) return TrackingState::kHolding;
  return TrackingState::kTracking;
}

}  // namespace zenith::ctl::tracking
