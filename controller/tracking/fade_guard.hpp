// A scan's estimate counts only when every level of its period is within fade_margin_db of the
// level the scan has been tracking: in a fade (rain, blockage) the C/N0 falls, the estimate
// scatters, and a correction fed by it would wander off the beacon; the memory holds instead.
// A fade that begins or ends within a period spoils its estimate too. The reference follows the
// mean of the accepted periods (τ = correction_filter_s) and is taken anew after
// the memory time without an accepted one (a level that stays lower: a new normal).
#pragma once

#include <cstddef>
#include <cstdint>

#include "controller/tracking/tracking_config.hpp"

namespace zenith::ctl::tracking {

class FadeGuard {
 public:
  FadeGuard(const TrackingConfig& config, double period_s) noexcept;

  void reset() noexcept;
  /// A usable level of the current period.
  void add(double level_dbm) noexcept {
    sum_dbm_ += level_dbm;
    if (count_ == 0 || level_dbm < min_dbm_) min_dbm_ = level_dbm;
    ++count_;
  }
  /// At a period's end: whether its estimate counts; starts the next period.
  bool accept(std::int64_t now_ns) noexcept;
  bool faded() const noexcept { return faded_; }

 private:
  double margin_db_;
  double gain_;  ///< 1 − exp(−period / τ)
  std::int64_t memory_ns_;
  double reference_dbm_ = 0.0;
  std::int64_t accepted_ns_ = 0;
  double sum_dbm_ = 0.0;
  double min_dbm_ = 0.0;
  std::size_t count_ = 0;
  bool have_reference_ = false;
  bool faded_ = false;
};

}  // namespace zenith::ctl::tracking
