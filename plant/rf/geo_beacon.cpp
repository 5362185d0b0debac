// The inclined geosynchronous orbit in the Earth-fixed frame and the station's topocentric view.
#include "plant/rf/geo_beacon.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace zenith::plant::rf {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kDay_s = 86'400.0;

Eigen::Matrix3d enu_from_ecef(double latitude_deg, double longitude_deg) noexcept {
  const double sp = std::sin(latitude_deg * kDeg), cp = std::cos(latitude_deg * kDeg);
  const double sl = std::sin(longitude_deg * kDeg), cl = std::cos(longitude_deg * kDeg);
  Eigen::Matrix3d m;
  m << -sl, cl, 0.0,           // east
      -sp * cl, -sp * sl, cp,  // north
      cp * cl, cp * sl, sp;    // up (the ellipsoid's normal)
  return m;
}

}  // namespace

Eigen::Vector3d station_ecef_m(double latitude_deg, double longitude_deg,
                               double height_m) noexcept {
  const double sp = std::sin(latitude_deg * kDeg), cp = std::cos(latitude_deg * kDeg);
  const double sl = std::sin(longitude_deg * kDeg), cl = std::cos(longitude_deg * kDeg);
  const double n = kWgs84A_m / std::sqrt(1.0 - kWgs84E2 * sp * sp);  // prime vertical radius
  return {(n + height_m) * cp * cl, (n + height_m) * cp * sl,
          (n * (1.0 - kWgs84E2) + height_m) * sp};
}

GeoBeacon::GeoBeacon(const GeoBeaconParams& params)
    : params_(params),
      inclination_rad_(params.inclination_deg * kDeg),
      station_m_(station_ecef_m(params.station_latitude_deg, params.station_longitude_deg,
                                params.station_height_m)),
      enu_from_ecef_(enu_from_ecef(params.station_latitude_deg, params.station_longitude_deg)) {
  const double lon = params.satellite_longitude_deg * kDeg;
  const Eigen::Vector3d mean = kGeoRadius_m * Eigen::Vector3d(std::cos(lon), std::sin(lon), 0.0);
  nominal_ = site_pointing(enu_from_ecef_ * (mean - station_m_));
}

Eigen::Vector3d GeoBeacon::satellite_ecef_m(std::int64_t t_ns) const noexcept {
  const double t_s = static_cast<double>(t_ns) * 1e-9;
  const double u = params_.node_phase_deg * kDeg + kEarthRate_rad_s * t_s;
  const double mean_lon =
      (params_.satellite_longitude_deg + params_.drift_deg_per_day * t_s / kDay_s) * kDeg;
  const double node_lon = mean_lon - u;  // the node regresses at −ω in the Earth-fixed frame
  const double cu = std::cos(u), su = std::sin(u);
  const double ci = std::cos(inclination_rad_), si = std::sin(inclination_rad_);
  const Eigen::Vector3d in_plane(cu, su * ci, su * si);
  const double cn = std::cos(node_lon), sn = std::sin(node_lon);
  return kGeoRadius_m * Eigen::Vector3d(cn * in_plane.x() - sn * in_plane.y(),
                                        sn * in_plane.x() + cn * in_plane.y(), in_plane.z());
}

Eigen::Vector3d GeoBeacon::direction_site(std::int64_t t_ns) const noexcept {
  return (enu_from_ecef_ * (satellite_ecef_m(t_ns) - station_m_)).normalized();
}

std::string GeoBeacon::summary() const {
  const double range_m = (satellite_ecef_m(0) - station_m_).norm();
  return fmt::format(
      "geostationary {:.3f} deg E (inclination {:.3f} deg, drift {:.4f} deg/day) from "
      "{:.4f} N {:.4f} E: nominal az {:.3f} el {:.3f} deg, range {:.0f} km",
      params_.satellite_longitude_deg, params_.inclination_deg, params_.drift_deg_per_day,
      params_.station_latitude_deg, params_.station_longitude_deg, nominal_.azimuth_deg,
      nominal_.elevation_deg, range_m / 1000.0);
}

}  // namespace zenith::plant::rf
