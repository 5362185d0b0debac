#include "controller/tracking/step_track.hpp"

#include <cmath>

#include "controller/mutation/mutant.hpp"

namespace zenith::ctl::tracking {
namespace {
// Re-centrings of the spiral before the step track climbs from its best anyway.
constexpr int kMaxSearches = 3;
}  // namespace

StepTrack::StepTrack(const TrackingConfig& config) noexcept
    : config_(config),
      step_rad_(step_size_rad(config)),
      settle_ns_(std::llround(config.settle_time_s * 1e9)),
      dwell_ns_(std::llround(config.dwell_time_s * 1e9)),
      memory_(config),
      spiral_(config) {}

void StepTrack::reset(std::int64_t now_ns, const Vec2& correction_rad) noexcept {
  memory_.clear();
  base_rad_ = correction_rad;
  direction_ = {1.0, 1.0};
  axis_ = 0;
  main_lobe_seen_ = false;
  searches_ = 0;
  dwells_ = 0;
  dwell_at(now_ns, base_rad_, Phase::kReference);
}

void StepTrack::dwell_at(std::int64_t now_ns, const Vec2& position_rad, Phase phase) noexcept {
  position_rad_ = position_rad;
  phase_ = phase;
  dwell_start_ns_ = now_ns + settle_ns_;
  dwell_sum_dbm_ = 0.0;
  dwell_count_ = 0;
  dwell_lost_ = false;
}

bool StepTrack::dwell(const CycleSample& sample) noexcept {
  if (sample.now_ns < dwell_start_ns_) return false;
  if (!sample.signal) dwell_lost_ = true;
  if (sample.usable && sample.measured_ns >= dwell_start_ns_) {
    dwell_sum_dbm_ += sample.level_dbm;
    ++dwell_count_;
  }
  // Complete when the levels of the whole dwell are in, or a latency later without them.
  const std::int64_t end_ns = dwell_start_ns_ + dwell_ns_;
  return (sample.usable && sample.measured_ns >= end_ns) ||
         sample.now_ns >= end_ns + config_.receiver_latency_ns + dwell_ns_;
}

void StepTrack::step(const CycleSample& sample, TrackerOutputs& out) noexcept {
  switch (phase_) {
    case Phase::kSearch:
      search(sample);
      break;
    case Phase::kTransit:
      transit(sample);
      break;
    case Phase::kMemory:
      position_rad_ = memory_.predict(sample.now_ns);
      [[fallthrough]];
    default:
      if (dwell(sample)) {
        ++dwells_;
        const bool lost = dwell_lost_ || dwell_count_ == 0;
        on_dwell(sample.now_ns, lost ? 0.0 : dwell_sum_dbm_ / dwell_count_, lost);
      }
  }
  out.offset_rad = position_rad_;
  out.correction_rad = phase_ == Phase::kMemory ? position_rad_ : base_rad_;
  out.estimated_offset_rad = out.correction_rad;
  out.scan_phase_rad = 0.0;
  out.estimates = dwells_;
  if (phase_ == Phase::kSearch || (phase_ == Phase::kTransit && transit_to_search_)) {
    out.state = TrackingState::kSearching;
  } else if (phase_ == Phase::kMemory) {
    out.state = memory_.expired(sample.now_ns) ? TrackingState::kDecaying : TrackingState::kHolding;
  } else {
    out.state = memory_.size() == 0 ? TrackingState::kAcquiring : TrackingState::kTracking;
  }
}

bool StepTrack::sidelobe(double level_dbm) const noexcept {
  return config_.sidelobe_guard_db > 0.0 &&
         level_dbm < config_.expected_peak_dbm - config_.sidelobe_guard_db;
}

void StepTrack::on_dwell(std::int64_t now_ns, double level_dbm, bool lost) noexcept {
  if (phase_ == Phase::kMemory) {
    on_memory_dwell(now_ns, level_dbm, lost);
    return;
  }
  const bool faded = !lost && dwells_ > 1 && level_dbm < reference_dbm_ - config_.fade_margin_db;
  if (lost || faded) {
    dwell_at(now_ns, memory_.size() > 0 ? memory_.predict(now_ns) : base_rad_, Phase::kMemory);
    return;
  }
  if (!sidelobe(level_dbm)) {
    main_lobe_seen_ = true;
    searches_ = 0;
  } else if (!main_lobe_seen_ && searches_ < kMaxSearches) {
    start_search(now_ns, Vec2::Zero());
    return;
  }
  climb(now_ns, level_dbm);
}

void StepTrack::climb(std::int64_t now_ns, double level_dbm) noexcept {
  const bool rose = level_dbm > reference_dbm_ + config_.hysteresis_db;
  switch (phase_) {
    case Phase::kReference:
      reference_dbm_ = level_dbm;
      memory_.add(now_ns, base_rad_);
      next_axis_step(now_ns);
      return;
    case Phase::kStep:
      if (rose || mutant_active(Mutant::kStepNoReversal)) {
        accept(now_ns, level_dbm);
        return;
      }
      direction_[axis_] = -direction_[axis_];
      dwell_at(now_ns, base_rad_ + step_rad_ * direction_[axis_] * Vec2::Unit(axis_),
               Phase::kReverse);
      return;
    default:  // kReverse
      if (rose) {
        accept(now_ns, level_dbm);
        return;
      }
      // Neither side is higher: the peak is within a step of the accepted position.
      axis_ = 1 - axis_;
      dwell_at(now_ns, base_rad_, Phase::kReference);
  }
}

void StepTrack::accept(std::int64_t now_ns, double level_dbm) noexcept {
  base_rad_ = position_rad_;
  reference_dbm_ = level_dbm;
  memory_.add(now_ns, base_rad_);
  axis_ = 1 - axis_;
  next_axis_step(now_ns);
}

void StepTrack::next_axis_step(std::int64_t now_ns) noexcept {
  dwell_at(now_ns, base_rad_ + step_rad_ * direction_[axis_] * Vec2::Unit(axis_), Phase::kStep);
}

void StepTrack::on_memory_dwell(std::int64_t now_ns, double level_dbm, bool lost) noexcept {
  const bool expired = memory_.expired(now_ns);
  if (!lost && (level_dbm >= reference_dbm_ - config_.fade_margin_db || expired)) {
    // The signal is back (or has stayed low for longer than the memory): climb from here,
    // unless the guard says this is not the main lobe.
    base_rad_ = position_rad_;
    reference_dbm_ = level_dbm;
    if (expired && sidelobe(level_dbm)) {
      main_lobe_seen_ = false;
      start_search(now_ns, Vec2::Zero());
      return;
    }
    dwell_at(now_ns, base_rad_, Phase::kReference);
    return;
  }
  dwell_at(now_ns, memory_.predict(now_ns), Phase::kMemory);
}

void StepTrack::start_search(std::int64_t now_ns, const Vec2& centre_rad) noexcept {
  ++searches_;
  phase_ = Phase::kTransit;
  transit_goal_rad_ = centre_rad;
  transit_to_search_ = true;
  dwell_start_ns_ = now_ns;
}

void StepTrack::search(const CycleSample& sample) noexcept {
  position_rad_ = spiral_.advance(sample);
  if (!spiral_.done()) return;
  phase_ = Phase::kTransit;
  transit_goal_rad_ = spiral_.best_rad();
  // The level only rose outwards: search again around the best (bounded), else climb from it.
  transit_to_search_ = spiral_.found() && spiral_.best_at_edge() && searches_ < kMaxSearches;
  if (transit_to_search_) ++searches_;
}

void StepTrack::transit(const CycleSample& sample) noexcept {
  const Vec2 to_go = transit_goal_rad_ - position_rad_;
  const double reach_rad = config_.search_speed_rad_s * sample.dt_s;
  if (to_go.norm() > reach_rad) {
    position_rad_ += to_go * (reach_rad / to_go.norm());
    return;
  }
  position_rad_ = transit_goal_rad_;
  if (transit_to_search_) {
    spiral_.start(transit_goal_rad_);
    phase_ = Phase::kSearch;
    return;
  }
  base_rad_ = transit_goal_rad_;
  dwell_at(sample.now_ns, base_rad_, Phase::kReference);
}

}  // namespace zenith::ctl::tracking
