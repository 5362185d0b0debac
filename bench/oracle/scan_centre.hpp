// The pointing of a scanning antenna is its scan centre (docs/requirements.md, "Tracking"): the
// true boresight averaged over one scan period. This is the bench's own figure of it, from the
// plant's truth alone: a centred moving mean of the unit vectors over one period, renormalised.
// A circle of any radius traced at a steady rate averages to its axis; a mount that lags or
// shrinks the circle still averages to where it scans about.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

namespace zenith::bench {

struct ScanCentre {
  bool valid = false;  ///< a whole period of samples around the instant
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();
};

/// For each sample i (times increasing, unit vectors), the mean of the samples within
/// [t_i − period/2, t_i + period/2], renormalised; invalid where the window reaches past either
/// end of the record or a gap longer than max_gap_ns lies inside it (the mean would lean to
/// one side). O(n): one pass of a sliding sum.
std::vector<ScanCentre> scan_centres(std::span<const std::int64_t> t_ns,
                                     std::span<const Eigen::Vector3d> boresight,
                                     std::int64_t period_ns, std::int64_t max_gap_ns);

}  // namespace zenith::bench
