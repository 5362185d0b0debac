// The tracker: one step() per 10 ms cycle, beside the control law. It pairs the receiver's
// newest level with where the β estimate says the beam pointed at the level's time, runs the
// selected mode, and returns the tangent-plane offset o at the reference r that the control law
// adds to it: r' = Exp_r(o) (offset_boresight). Pure computation; step() never allocates or
// throws. Modes and maths: docs/acu.md, "Tracking".
//
//   Tracker tracker(config);                 // throws on a bad config, naming the key
//   tracker.reset(sync_ns);                  // program track, nothing applied
//   tracker.set_mode(TrackingMode::kConicalScan, sync_ns);
//   tracker.step(inputs, outputs);           // every cycle; outputs.offset_rad → the law
#pragma once

#include <cstdint>

#include "controller/tracking/boresight_history.hpp"
#include "controller/tracking/conical_scan.hpp"
#include "controller/tracking/cross_scan.hpp"
#include "controller/tracking/step_track.hpp"
#include "controller/tracking/tracking_io.hpp"

namespace zenith::ctl::tracking {

class Tracker {
 public:
  /// Throws std::invalid_argument with validate(config)'s message for an unusable config.
  explicit Tracker(const TrackingConfig& config);

  /// Forgets everything; starts in the configured mode with no correction.
  void reset(std::int64_t sync_ns) noexcept;
  /// Switches mode at the next step; the correction reached is handed over (program track
  /// drops it). Selecting the current mode restarts it from its correction.
  void set_mode(TrackingMode mode, std::int64_t sync_ns) noexcept;
  /// One cycle. Never allocates, never throws.
  void step(const TrackerInputs& inputs, TrackerOutputs& outputs) noexcept;

  TrackingMode mode() const noexcept { return mode_; }
  const TrackingConfig& config() const noexcept { return config_; }
  const StepTrack& step_track() const noexcept { return step_track_; }

 private:
  CycleSample sample(const TrackerInputs& inputs) noexcept;

  TrackingConfig config_;
  BoresightHistory history_;
  ConicalScan conical_;
  CrossScan cross_;
  StepTrack step_track_;
  TrackingMode mode_ = TrackingMode::kProgram;
  Vec2 last_correction_rad_ = Vec2::Zero();
  std::int64_t last_sync_ns_ = 0;
  std::int64_t last_received_ns_ = 0;
  bool started_ = false;
};

}  // namespace zenith::ctl::tracking
