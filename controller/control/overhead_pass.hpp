// Satellite passes for tests and tuning: a circular orbit over a spherical, non-rotating Earth,
// seen from the site. Enough to give the real shape of a pass (slow at the horizon, fastest at
// culmination, the azimuth swinging by 180° within seconds when the pass is nearly overhead).
#pragma once

#include <cstdint>

#include "controller/control/command.hpp"

namespace zenith::ctl {

struct OverheadPass {
  double altitude_m = 500e3;
  double max_elevation_rad = deg_to_rad(89.9);  ///< at culmination; π/2 goes through zenith
  double heading_rad = deg_to_rad(30.0);        ///< site azimuth of the motion at culmination
  std::int64_t culmination_ns = 0;
};

/// Site direction of the satellite at t.
SitePointing pass_direction(const OverheadPass& pass, std::int64_t t_ns) noexcept;

/// Great-circle angular rate of the line of sight at culmination, rad/s.
double pass_peak_rate_rad_s(const OverheadPass& pass) noexcept;

/// Time from culmination at which the pass is at `elevation_rad` (below the maximum).
std::int64_t pass_half_duration_ns(const OverheadPass& pass, double elevation_rad) noexcept;

/// A program-track table of the pass, one point every `step_ns` over [from, to].
ProgramTrackCommand pass_table(const OverheadPass& pass, std::int64_t from_ns, std::int64_t to_ns,
                               std::int64_t step_ns);

}  // namespace zenith::ctl
