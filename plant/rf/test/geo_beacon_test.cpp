// The geostationary beacon: fixed without inclination, where a spherical-Earth look angle puts
// it, the figure-of-eight's height r_geo sin i / (r_geo cos i − r_e) seen from the sub-satellite
// point and its width r_geo |Δλ| / range, the drift of the mean longitude.
#include "plant/rf/geo_beacon.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace zenith::plant::rf {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr std::int64_t kSiderealDayNs =
    static_cast<std::int64_t>(2 * std::numbers::pi / kEarthRate_rad_s * 1e9);

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// The instant of argument of latitude u (node phase 0).
std::int64_t at_u(double u_rad) {
  return static_cast<std::int64_t>(std::llround(u_rad / kEarthRate_rad_s * 1e9));
}

TEST(GeoBeacon, WithoutInclinationItStandsStill) {
  GeoBeaconParams p;
  p.inclination_deg = 0.0;
  const GeoBeacon geo(p);
  const Eigen::Vector3d d0 = geo.direction_site(0);
  double worst = 0.0;
  for (std::int64_t t = 0; t <= kSiderealDayNs; t += kSiderealDayNs / 97) {
    worst = std::max(worst, angle_between(geo.direction_site(t), d0));
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(angle_between(d0, geo.nominal().direction_site), 1e-12);
}

TEST(GeoBeacon, NominalLookAngleAsOnASphericalEarth) {
  const GeoBeaconParams p;  // 48.1 N 11.6 E, satellite at 13 E
  const GeoBeacon geo(p);
  // Spherical Earth: cos γ = cos φ cos Δλ, el = atan((cos γ − r_e/r) / sin γ),
  // az = 180° − atan(tan Δλ / sin φ) for a satellite east of south. The ellipsoid moves the
  // elevation by up to about 0.2° at mid latitudes.
  const double phi = p.station_latitude_deg * kDeg;
  const double dl = (p.satellite_longitude_deg - p.station_longitude_deg) * kDeg;
  const double cg = std::cos(phi) * std::cos(dl);
  const double sg = std::sqrt(1 - cg * cg);
  const double el = std::atan((cg - kWgs84A_m / kGeoRadius_m) / sg) / kDeg;
  const double az = 180.0 - std::atan(std::tan(dl) / std::sin(phi)) / kDeg;
  EXPECT_NEAR(geo.nominal().elevation_deg, el, 0.3);
  EXPECT_NEAR(geo.nominal().azimuth_deg, az, 0.05);
  EXPECT_NE(geo.summary().find("nominal az 178."), std::string::npos) << geo.summary();
}

TEST(GeoBeacon, FigureOfEightHeightFromTheSubSatellitePoint) {
  GeoBeaconParams p;
  p.station_latitude_deg = 0.0;
  p.station_longitude_deg = p.satellite_longitude_deg = 20.0;
  p.station_height_m = 0.0;
  p.inclination_deg = 1.0;
  const GeoBeacon geo(p);
  const double i = 1.0 * kDeg;
  // At u = 90° the satellite is r sin i north of the equator and r cos i out: seen from below,
  // tan α = r sin i / (r cos i − r_e), about i r / (r − r_e) = 1.178 i.
  const double alpha =
      std::atan(kGeoRadius_m * std::sin(i) / (kGeoRadius_m * std::cos(i) - kWgs84A_m));
  EXPECT_NEAR(alpha / i, kGeoRadius_m / (kGeoRadius_m - kWgs84A_m), 2e-4);
  const Eigen::Vector3d zenith = Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(angle_between(geo.direction_site(at_u(std::numbers::pi / 2)), zenith), alpha, 1e-9);
  EXPECT_GT(geo.direction_site(at_u(std::numbers::pi / 2)).y(), 0.0);  // north at u = 90°
  EXPECT_LT(geo.direction_site(at_u(3 * std::numbers::pi / 2)).y(), 0.0);
  // And that is the largest excursion of the day.
  double worst = 0.0;
  for (std::int64_t t = 0; t <= kSiderealDayNs; t += 60'000'000'000) {
    worst = std::max(worst, angle_between(geo.direction_site(t), zenith));
  }
  EXPECT_NEAR(worst, alpha, 1e-6);
}

TEST(GeoBeacon, FigureOfEightWidthAtTwiceTheDailyRate) {
  GeoBeaconParams p;
  p.station_latitude_deg = 45.0;
  p.station_longitude_deg = p.satellite_longitude_deg = 0.0;
  p.inclination_deg = 2.0;
  const GeoBeacon geo(p);
  const SitePointing nominal = geo.nominal();
  EXPECT_NEAR(nominal.azimuth_deg, 180.0, 1e-9);
  const double i = p.inclination_deg * kDeg;
  // The sub-satellite point lags by Δλ = atan2(sin u cos i, cos u) − u ≈ −(i²/4) sin 2u: west
  // in the first and third quarters, east in the others; on the sky r |Δλ| / range.
  for (const double u_deg : {45.0, 135.0, 225.0, 315.0}) {
    const double u = u_deg * kDeg;
    const double dl = std::atan2(std::sin(u) * std::cos(i), std::cos(u)) - u;
    const double dl_wrapped = std::remainder(dl, 2 * std::numbers::pi);
    const std::int64_t t = at_u(u);
    const double range = (geo.satellite_ecef_m(t) - geo.station_m()).norm();
    const double expected_rad = kGeoRadius_m * std::cos(i * std::sin(u)) * dl_wrapped / range;
    const Eigen::Vector3d d = geo.direction_site(t);
    // Facing south, east is to the left: the east component of the direction.
    EXPECT_NEAR(std::asin(d.x()), expected_rad, 0.02 * std::abs(expected_rad)) << u_deg;
    EXPECT_NEAR(std::abs(dl_wrapped), i * i / 4, 1e-3 * i * i) << u_deg;
  }
  // The elevation follows the latitude once a day: up at u = 90°, down at 270°.
  const double up = site_pointing(geo.direction_site(at_u(std::numbers::pi / 2))).elevation_deg;
  const double down =
      site_pointing(geo.direction_site(at_u(3 * std::numbers::pi / 2))).elevation_deg;
  EXPECT_GT(up - nominal.elevation_deg, 0.5 * p.inclination_deg);
  EXPECT_GT(nominal.elevation_deg - down, 0.5 * p.inclination_deg);
}

TEST(GeoBeacon, DriftMovesTheMeanLongitude) {
  GeoBeaconParams p;
  p.inclination_deg = 0.0;
  p.drift_deg_per_day = 0.5;
  const GeoBeacon geo(p);
  const Eigen::Vector3d s = geo.satellite_ecef_m(86'400'000'000'000);
  EXPECT_NEAR(std::atan2(s.y(), s.x()) / kDeg, p.satellite_longitude_deg + 0.5, 1e-9);
  EXPECT_NEAR(s.norm(), kGeoRadius_m, 1e-6);
  EXPECT_NEAR(s.z(), 0.0, 1e-6);
}

}  // namespace
}  // namespace zenith::plant::rf
