// A time-tagged table of boresights (mount frame), interpolated by a cubic Hermite spline on the
// unit vectors, then normalised. Interpolating vectors instead of az/el makes a pass over
// zenith as smooth as any other part of the sky (az jumps by 180° there; the vector does not).
//
// Tangents are the three-point (parabolic) derivative at each knot, second-order accurate for
// uneven spacing, one-sided at the two ends; with equal spacing this is Catmull-Rom. Before the
// first knot the track holds the first boresight, after the last it holds the last, both with
// zero velocity (the antenna waits at the start and stops at the end; the joint limiter
// shapes the stop).
#pragma once

#include <cstdint>
#include <vector>

#include "controller/control/reference_sample.hpp"

namespace zenith::ctl {

struct TrackKnot {
  std::int64_t t_ns = 0;           ///< bus time
  Vec3 boresight = Vec3::UnitZ();  ///< mount frame, unit
};

class ProgramTrack {
 public:
  ProgramTrack() = default;
  /// Preconditions (checked by command validation, asserted here by throwing
  /// std::invalid_argument): at least two knots, strictly increasing times, finite unit vectors.
  explicit ProgramTrack(std::vector<TrackKnot> knots);

  /// The reference at t. Never allocates or throws; O(log n).
  ReferenceSample evaluate(std::int64_t t_ns) const noexcept;

  std::int64_t start_ns() const noexcept { return knots_.front().t_ns; }
  std::int64_t end_ns() const noexcept { return knots_.back().t_ns; }
  const std::vector<TrackKnot>& knots() const noexcept { return knots_; }

 private:
  std::vector<TrackKnot> knots_;
  std::vector<Vec3> tangents_per_s_;  ///< dc/dt at each knot
};

}  // namespace zenith::ctl
