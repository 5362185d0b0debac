// Step track (geostationary satellites; the reference is a fixed hold): hill climbing on the
// dwell-averaged level, one tangent axis after the other (docs/acu.md, "Tracking"):
//   reference dwell at the accepted position p → L_ref;
//   step to p + s·d_i e_i, dwell → L₁; L₁ > L_ref + h: accept (p moves, d_i kept);
//   else reverse d_i and step to p + s·d_i e_i, dwell → L₂; L₂ > L_ref + h: accept;
//   else the peak is within a step: back to p, next axis, new reference dwell.
// Each accepted or confirmed p is a fix of the memory track. A dwell without signal, or a
// level more than fade_margin_db below the last reference, is a fade: the position follows the
// memory track until a dwell is back within the margin (then climbing resumes there) or the
// memory time has passed. Sidelobe guard (sidelobe_guard_db > 0): a locked level more than the
// guard below expected_peak_dbm, before the main lobe was seen or once the memory has expired,
// starts a spiral search around the program direction; its best position is climbed from.
#pragma once

#include <array>
#include <cstdint>

#include "controller/tracking/memory_track.hpp"
#include "controller/tracking/spiral_search.hpp"
#include "controller/tracking/tracking_io.hpp"

namespace zenith::ctl::tracking {

class StepTrack {
 public:
  explicit StepTrack(const TrackingConfig& config) noexcept;

  void reset(std::int64_t now_ns, const Vec2& correction_rad) noexcept;
  void step(const CycleSample& sample, TrackerOutputs& out) noexcept;

  const MemoryTrack& memory() const noexcept { return memory_; }

 private:
  enum class Phase : std::uint8_t { kReference, kStep, kReverse, kMemory, kTransit, kSearch };
  /// Commands `position` and starts a dwell there (after the settle time).
  void dwell_at(std::int64_t now_ns, const Vec2& position_rad, Phase phase) noexcept;
  /// Adds the cycle to the dwell; true when the dwell is complete.
  bool dwell(const CycleSample& sample) noexcept;
  void on_dwell(std::int64_t now_ns, double level_dbm, bool lost) noexcept;
  void climb(std::int64_t now_ns, double level_dbm) noexcept;
  void accept(std::int64_t now_ns, double level_dbm) noexcept;
  void next_axis_step(std::int64_t now_ns) noexcept;
  void on_memory_dwell(std::int64_t now_ns, double level_dbm, bool lost) noexcept;
  bool sidelobe(double level_dbm) const noexcept;
  void start_search(std::int64_t now_ns, const Vec2& centre_rad) noexcept;
  void search(const CycleSample& sample) noexcept;
  /// Moves towards the transit's goal at the search speed; then starts what follows it.
  void transit(const CycleSample& sample) noexcept;

  TrackingConfig config_;
  double step_rad_;
  std::int64_t settle_ns_;
  std::int64_t dwell_ns_;
  MemoryTrack memory_;
  SpiralSearch spiral_;

  Phase phase_ = Phase::kReference;
  Vec2 base_rad_ = Vec2::Zero();      ///< accepted position
  Vec2 position_rad_ = Vec2::Zero();  ///< commanded now
  std::array<double, 2> direction_{1.0, 1.0};
  int axis_ = 0;
  double reference_dbm_ = 0.0;
  bool main_lobe_seen_ = false;
  int searches_ = 0;  ///< since the main lobe was last seen
  // The dwell in progress.
  std::int64_t dwell_start_ns_ = 0;
  double dwell_sum_dbm_ = 0.0;
  int dwell_count_ = 0;
  bool dwell_lost_ = false;
  // The transit in progress: to goal, then a search there or a reference dwell.
  Vec2 transit_goal_rad_ = Vec2::Zero();
  bool transit_to_search_ = false;
  std::uint32_t dwells_ = 0;
};

}  // namespace zenith::ctl::tracking
