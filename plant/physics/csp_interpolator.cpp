// Linear CSP interpolation with a one-period delay (see the header).
#include "plant/physics/csp_interpolator.hpp"

#include <algorithm>
#include <stdexcept>

namespace zenith::plant {

CspInterpolator::CspInterpolator(std::int64_t nominal_period_ns)
    : nominal_period_ns_(nominal_period_ns), period_ns_(nominal_period_ns) {
  if (nominal_period_ns <= 0) {
    throw std::invalid_argument("CspInterpolator: nominal period must be positive");
  }
}

void CspInterpolator::reset(double position_rad, std::int64_t now_ns) noexcept {
  queued_ = 0;
  previous_rad_ = current_rad_ = position_rad;
  current_ns_ = now_ns;
  period_ns_ = nominal_period_ns_;
  current_is_sync_ = false;
}

void CspInterpolator::push(double target_rad, std::int64_t sync_ns) noexcept {
  if (queued_ == kQueue) {
    std::copy(queue_.begin() + 1, queue_.end(), queue_.begin());
    --queued_;
  }
  queue_[queued_++] = {target_rad, sync_ns};
}

PositionSetpoint CspInterpolator::at_latched(std::int64_t t_ns) const noexcept {
  const double fraction = static_cast<double>(t_ns - current_ns_) / static_cast<double>(period_ns_);
  if (fraction >= 1.0) return {current_rad_, 0.0};
  const double step_rad = current_rad_ - previous_rad_;
  const double velocity = step_rad / (static_cast<double>(period_ns_) * 1e-9);
  if (fraction <= 0.0) return {previous_rad_, velocity};
  return {previous_rad_ + step_rad * fraction, velocity};
}

PositionSetpoint CspInterpolator::at(std::int64_t t_ns) noexcept {
  std::size_t latched = 0;
  while (latched < queued_ && queue_[latched].sync_ns <= t_ns) {
    const Pending& p = queue_[latched++];
    // Start the new ramp from where the demand stands at its SYNC, so that a target arriving
    // before the previous ramp finished does not make the demand jump.
    const PositionSetpoint now = at_latched(p.sync_ns);
    const std::int64_t gap_ns = p.sync_ns - current_ns_;
    const bool plausible = current_is_sync_ && gap_ns > 0 && 2 * gap_ns <= 5 * nominal_period_ns_;
    period_ns_ = plausible ? gap_ns : nominal_period_ns_;
    current_is_sync_ = true;
    previous_rad_ = now.position_rad;
    current_rad_ = p.target_rad;
    current_ns_ = p.sync_ns;
  }
  if (latched > 0) {
    std::copy(queue_.begin() + static_cast<std::ptrdiff_t>(latched),
              queue_.begin() + static_cast<std::ptrdiff_t>(queued_), queue_.begin());
    queued_ -= latched;
  }
  return at_latched(t_ns);
}

}  // namespace zenith::plant
