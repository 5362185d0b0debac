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

namespace {
double fading(const TrackingConfig& config, double period_s) noexcept {
  return std::exp(-period_s / config.correction_filter_s);
}
}  // namespace

// The gains of the fading-memory polynomial filter of degree one (Brookner, "Tracking and
// Kalman Filtering Made Easy", ch. 1): critically damped, the memory τ of the first-order filter.
ScanCorrection::ScanCorrection(const TrackingConfig& config, double estimate_period_s) noexcept
    : alpha_(1.0 - fading(config, estimate_period_s) * fading(config, estimate_period_s)),
      beta_((1.0 - fading(config, estimate_period_s)) * (1.0 - fading(config, estimate_period_s))),
      extrapolate_s_(config.correction_filter_s),
      ramp_ns_(std::max<std::int64_t>(1, std::llround(estimate_period_s * 1e9))),
      memory_ns_(std::llround(config.scan_memory_time_s * 1e9)),
      decay_s_(config.correction_decay_s) {}

void ScanCorrection::reset(std::int64_t now_ns, const Vec2& correction_rad) noexcept {
  filtered_rad_ = ramp_from_rad_ = current_rad_ = correction_rad;
  rate_rad_s_.setZero();
  estimated_axes_.setZero();
  ramp_start_ns_ = last_update_ns_ = now_ns;
  // A correction handed over from another mode is held and decays like an estimated one.
  estimated_ = !correction_rad.isZero();
}

Vec2 ScanCorrection::target(std::int64_t now_ns) const noexcept {
  const double since_s = static_cast<double>(now_ns - last_update_ns_) * 1e-9;
  return filtered_rad_ + std::min(since_s, extrapolate_s_) * rate_rad_s_;
}

void ScanCorrection::update(std::int64_t now_ns, const Vec2& beacon_rad) noexcept {
  update_axes(now_ns, beacon_rad, Vec2::Ones());
}

void ScanCorrection::update_axis(std::int64_t now_ns, int axis, double beacon_rad) noexcept {
  Vec2 beacon = Vec2::Zero();
  beacon(axis) = beacon_rad;
  Vec2 mask = Vec2::Zero();
  mask(axis) = 1.0;
  update_axes(now_ns, beacon, mask);
}

void ScanCorrection::update_axes(std::int64_t now_ns, const Vec2& beacon_rad,
                                 const Vec2& measured_axes) noexcept {
  const double period_s = static_cast<double>(ramp_ns_) * 1e-9;
  const double dt_s = std::max(static_cast<double>(now_ns - last_update_ns_) * 1e-9, period_s);
  // The estimate belongs to the period's middle: carried to now at the rate.
  const Vec2 measured_rad = beacon_rad + 0.5 * period_s * rate_rad_s_;
  const Vec2 predicted_rad = target(now_ns);
  const Vec2 residual_rad = (measured_rad - predicted_rad).cwiseProduct(measured_axes);
  // An axis's first estimate is taken whole: from a program track's offset (a step) the rate
  // would otherwise overshoot.
  const Vec2 first = measured_axes.cwiseProduct(Vec2::Ones() - estimated_axes_);
  const Vec2 later = measured_axes - first;
  filtered_rad_ = predicted_rad + residual_rad.cwiseProduct(first + alpha_ * later);
  rate_rad_s_ += (beta_ / dt_s) * residual_rad.cwiseProduct(later);
  estimated_axes_ = estimated_axes_.cwiseMax(measured_axes);
  ramp_from_rad_ = current_rad_;
  ramp_start_ns_ = last_update_ns_ = now_ns;
  estimated_ = true;
}

Vec2 ScanCorrection::advance(std::int64_t now_ns, double dt_s) noexcept {
  // Past τ without an estimate the rate is no longer followed: its motion is kept, the rate
  // dropped (target() is continuous across it).
  if (static_cast<double>(now_ns - last_update_ns_) * 1e-9 >= extrapolate_s_ &&
      !rate_rad_s_.isZero()) {
    filtered_rad_ += extrapolate_s_ * rate_rad_s_;
    rate_rad_s_.setZero();
  }
  if (estimated_ && now_ns - last_update_ns_ > memory_ns_) {
    // Without signal for too long: the target, and where the ramp starts, decay together.
    const double keep = std::exp(-dt_s / decay_s_);
    filtered_rad_ *= keep;
    ramp_from_rad_ *= keep;
  }
  const double w = std::clamp(
      static_cast<double>(now_ns - ramp_start_ns_) / static_cast<double>(ramp_ns_), 0.0, 1.0);
  current_rad_ = ramp_from_rad_ + w * (target(now_ns) - ramp_from_rad_);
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
