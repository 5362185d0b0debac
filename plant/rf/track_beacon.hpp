// A beacon along a table of (t_s, az_deg, el_deg) in the site frame (the case's pass): a cubic
// spline (C², parabolic run-out at the ends) through the rows' unit vectors, renormalised. Unit
// vectors, not angles: an azimuth wrap or a pass through zenith is nothing special. Before the
// first row it holds the first direction, after the last the last.
//
// The bench's oracle and the controller's program track interpolate such tables with a cubic
// Hermite of three-point tangents (C¹); the plant's spline is written apart on purpose, so that
// the plant is not the controller's code; the two differ by the interpolation error
// (docs/plant-rf.md).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "plant/rf/rf_params.hpp"

namespace zenith::plant::rf {

/// The site (ENU) unit vector of an azimuth (clockwise from north) and elevation, degrees.
Eigen::Vector3d site_direction(double az_deg, double el_deg) noexcept;

class TrackBeacon {
 public:
  /// Throws std::invalid_argument for fewer than two rows, times not strictly increasing or
  /// non-finite values.
  explicit TrackBeacon(const std::vector<TrackPoint>& rows);

  /// The unit direction at t_ns from the plant's start. O(log n); never allocates.
  Eigen::Vector3d direction_site(std::int64_t t_ns) const noexcept;

  double first_s() const noexcept { return t_s_.front(); }
  double last_s() const noexcept { return t_s_.back(); }

 private:
  std::vector<double> t_s_;
  std::vector<Eigen::Vector3d> unit_;
  std::vector<Eigen::Vector3d> second_;  ///< d²(unit)/dt² at each row (the spline's moments)
};

}  // namespace zenith::plant::rf
