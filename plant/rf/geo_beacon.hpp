// A geostationary satellite's beacon seen from the station (docs/plant-rf.md, "Geostationary
// beacon"): a circular orbit of radius r_geo at the sidereal rate, inclined by i, in the
// Earth-fixed frame
//   p(t) = R_z(λ(t) − u(t)) · r_geo [cos u, sin u cos i, sin u sin i],
//   u(t) = u0 + ω t (argument of latitude),  λ(t) = λ0 + drift × t (mean longitude),
// whose sub-satellite point traces the daily figure-of-eight: latitude asin(sin i sin u) ≈ i sin u,
// longitude λ + atan2(sin u cos i, cos u) − u ≈ λ − (i²/4) sin 2u. The station is on the
// WGS 84 ellipsoid; the direction is the topocentric one in the site frame (ENU).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "plant/kinematics/site_frame.hpp"
#include "plant/rf/rf_params.hpp"

namespace zenith::plant::rf {

inline constexpr double kGeoRadius_m = 42'164'172.0;      ///< geosynchronous orbit radius
inline constexpr double kEarthRate_rad_s = 7.2921150e-5;  ///< sidereal rotation (IERS)
inline constexpr double kWgs84A_m = 6'378'137.0;          ///< equatorial radius
inline constexpr double kWgs84E2 = 6.69437999014e-3;      ///< first eccentricity squared

/// The station's Earth-fixed (ECEF) position, m.
Eigen::Vector3d station_ecef_m(double latitude_deg, double longitude_deg, double height_m) noexcept;

class GeoBeacon {
 public:
  explicit GeoBeacon(const GeoBeaconParams& params);

  /// The satellite's ECEF position at t_ns from the plant's start, m.
  Eigen::Vector3d satellite_ecef_m(std::int64_t t_ns) const noexcept;
  /// The unit direction to the satellite in the site frame (ENU). Never allocates.
  Eigen::Vector3d direction_site(std::int64_t t_ns) const noexcept;

  /// Where the satellite's mean position (zero inclination) is seen at t = 0.
  SitePointing nominal() const noexcept { return nominal_; }
  const Eigen::Vector3d& station_m() const noexcept { return station_m_; }
  /// "geostationary 13.000 deg E, i 0.050 deg: nominal az 178.123 el 35.456 deg, range ..."
  std::string summary() const;

 private:
  GeoBeaconParams params_;
  double inclination_rad_;
  Eigen::Vector3d station_m_;
  Eigen::Matrix3d enu_from_ecef_;  ///< rows: east, north, up at the station
  SitePointing nominal_;
};

}  // namespace zenith::plant::rf
