#include "tools/calibrate/telemetry_sightings.hpp"

#include <cmath>

#include "controller/control/site_tangent.hpp"

namespace zenith::calibrate {
namespace {

using ctl::deg_to_rad;
using ctl::Vec3;

// The telemetry's codes (tools/dds/contract/acu.idl): AcuState tracking, kTrackingStateTracking.
constexpr double kStateTracking = 2.0;
constexpr double kTrackingStateTracking = 2.0;

struct Columns {
  std::size_t state, est_valid, az, el, b1, b2, b3, tracking_state, xel, el_offset, estimates;
  explicit Columns(const CsvTable& t)
      : state(t.column("state")),
        est_valid(t.column("est_valid")),
        az(t.column("commanded_az_deg")),
        el(t.column("commanded_el_deg")),
        b1(t.column("beta1_rad")),
        b2(t.column("beta2_rad")),
        b3(t.column("beta3_rad")),
        tracking_state(t.column("tracking_state")),
        xel(t.column("tracking_offset_xel_deg")),
        el_offset(t.column("tracking_offset_el_deg")),
        estimates(t.column("tracking_estimates")) {}
};

// The beacon's direction moved by −(xel, el) on the sky's local axes there (site_tangent.hpp).
Vec3 scan_centre(double az_deg, double el_deg, double xel_deg, double el_offset_deg) {
  const double a = deg_to_rad(az_deg), e = deg_to_rad(el_deg);
  const Vec3 s = ctl::site_vector_from_pointing({a, e});
  const Vec3 t = -(ctl::site_local_axes({a, e}).transpose() *
                   ctl::Vec2(deg_to_rad(xel_deg), deg_to_rad(el_offset_deg)));
  const double angle = t.norm();
  return angle < 1e-15 ? s : (std::cos(angle) * s + std::sin(angle) / angle * t).normalized();
}

}  // namespace

std::vector<ctl::calibration::Sighting> sightings_from_telemetry(const CsvTable& t,
                                                                 const SightingOptions& options,
                                                                 SightingStats& stats) {
  const Columns c(t);
  std::vector<ctl::calibration::Sighting> out;
  std::size_t start = 0;  // first row of the current period
  bool clean = true;      // tracked throughout the period so far
  Vec3 beta_sum = Vec3::Zero();
  for (std::size_t row = 0; row < t.rows(); ++row) {
    const bool tracking = t.at(row, c.state) == kStateTracking &&
                          t.at(row, c.tracking_state) == kTrackingStateTracking &&
                          t.at(row, c.est_valid) != 0.0;
    const bool period_ended = row > 0 && t.at(row, c.estimates) != t.at(row - 1, c.estimates);
    if (period_ended) {
      ++stats.periods;
      const std::size_t n = row - start;
      // Near the zenith the sky's local axes turn with the azimuth within a period, and the
      // estimate, on the axes of the period's end, no longer belongs to its middle.
      const bool below_zenith = t.at(start + n / 2, c.el) <= options.max_elevation_deg;
      if (clean && n > 0 && below_zenith && t.at(row, c.estimates) > options.skip_estimates) {
        ctl::calibration::Sighting s;
        for (int i = 0; i < 3; ++i) s.beta_measured_rad[i] = beta_sum[i] / static_cast<double>(n);
        const std::size_t mid = start + n / 2;
        s.target_site =
            scan_centre(t.at(mid, c.az), t.at(mid, c.el), t.at(row, c.xel), t.at(row, c.el_offset));
        out.push_back(s);
        ++stats.accepted;
      }
      start = row;
      clean = true;
      beta_sum.setZero();
    }
    clean = clean && tracking;
    beta_sum += Vec3(t.at(row, c.b1), t.at(row, c.b2), t.at(row, c.b3));
  }
  return out;
}

}  // namespace zenith::calibrate
