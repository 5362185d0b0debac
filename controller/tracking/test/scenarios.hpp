// Directions the tracking tests use: a slow pass at constant elevation with the beacon off it by
// a heading error, and a geostationary satellite's figure-of-eight around a fixed hold.
#pragma once

#include <cmath>

#include "controller/tracking/test/tracking_loop.hpp"

namespace zenith::ctl::tracking::test {

inline constexpr double kPassElRad = deg_to_rad(40.0);
inline constexpr double kPassAzRateRadS = deg_to_rad(0.2);

/// The program track of the pass: az from 30° at 0.2°/s, el 40°.
inline Vec3 pass_reference(std::int64_t t_ns) {
  const double t_s = static_cast<double>(t_ns) * 1e-9;
  return boresight_from_pointing({deg_to_rad(30.0) + kPassAzRateRadS * t_s, kPassElRad});
}

/// The beacon of the same pass seen through a heading error that puts it `offset_rad` (great
/// circle) beside the program track.
inline DirectionFn pass_beacon(double offset_rad) {
  const double heading_rad = offset_rad / std::cos(kPassElRad);
  return [heading_rad](std::int64_t t_ns) {
    const double t_s = static_cast<double>(t_ns) * 1e-9;
    return boresight_from_pointing(
        {deg_to_rad(30.0) + heading_rad + kPassAzRateRadS * t_s, kPassElRad});
  };
}

/// A fixed direction.
inline DirectionFn fixed(const Vec3& direction) {
  return [direction](std::int64_t) { return direction; };
}

/// A geostationary satellite held at `hold`: el ± amplitude over `period_s`, az (tangent x) at
/// twice the rate and half the amplitude, the figure-of-eight of a small inclination.
inline DirectionFn figure_of_eight(const Vec3& hold, double amplitude_rad, double period_s) {
  return [hold, amplitude_rad, period_s](std::int64_t t_ns) {
    const double w = 2.0 * kPi * static_cast<double>(t_ns) * 1e-9 / period_s;
    return offset_boresight(
        hold, Vec2(0.5 * amplitude_rad * std::sin(2.0 * w), amplitude_rad * std::sin(w)));
  };
}

inline const Vec3 kHold = boresight_from_pointing({deg_to_rad(160.0), deg_to_rad(35.0)});

}  // namespace zenith::ctl::tracking::test
