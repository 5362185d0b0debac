#include "controller/tracking/fade_guard.hpp"

#include <cmath>

namespace zenith::ctl::tracking {

FadeGuard::FadeGuard(const TrackingConfig& config, double period_s) noexcept
    : margin_db_(config.fade_margin_db),
      gain_(1.0 - std::exp(-period_s / config.correction_filter_s)),
      memory_ns_(std::llround(config.scan_memory_time_s * 1e9)) {}

void FadeGuard::reset() noexcept {
  have_reference_ = faded_ = false;
  sum_dbm_ = 0.0;
  count_ = 0;
}

bool FadeGuard::accept(std::int64_t now_ns) noexcept {
  if (count_ == 0) return false;
  const double mean_dbm = sum_dbm_ / static_cast<double>(count_);
  sum_dbm_ = 0.0;
  count_ = 0;
  if (!have_reference_ || now_ns - accepted_ns_ > memory_ns_) {
    reference_dbm_ = mean_dbm;
    have_reference_ = true;
  } else if (min_dbm_ < reference_dbm_ - margin_db_) {
    faded_ = true;
    return false;
  }
  reference_dbm_ += gain_ * (mean_dbm - reference_dbm_);
  accepted_ns_ = now_ns;
  faded_ = false;
  return true;
}

}  // namespace zenith::ctl::tracking
