#include "bench/cases/trajectory_table.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "controller/control/overhead_pass.hpp"

namespace zenith::bench {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

double wrap_deg(double deg) {
  const double w = std::fmod(deg, 360.0);
  return w < 0.0 ? w + 360.0 : (w >= 360.0 ? 0.0 : w);
}

/// Samples f(τ) at τ = k·step for τ in [0, length], at case time start + τ.
template <typename F>
std::vector<TablePoint> sample(double start_s, double length_s, double step_s, F&& f) {
  std::vector<TablePoint> out;
  const auto n = static_cast<std::int64_t>(std::floor(length_s / step_s + 1e-9));
  out.reserve(static_cast<std::size_t>(n + 1));
  for (std::int64_t k = 0; k <= n; ++k) {
    const double tau = static_cast<double>(k) * step_s;
    const SiteDeg s = f(tau);
    out.push_back({start_s + tau, wrap_deg(s.az_deg), s.el_deg});
  }
  return out;
}

}  // namespace

std::vector<TablePoint> expand_trajectory(const TestCase& tc, double step_s) {
  if (!(step_s > 0.0)) throw std::invalid_argument("expand_trajectory: step_s must be > 0");
  const double start = tc.start_s;
  const double remaining = tc.duration_s - start;
  const auto* hold = std::get_if<HoldTrajectory>(&tc.trajectory);
  if (hold != nullptr) {
    if (!hold->at) return {};
    return {{start, wrap_deg(hold->at->az_deg), hold->at->el_deg}};
  }
  if (const auto* p = std::get_if<PointsTrajectory>(&tc.trajectory)) {
    double total = 0.0;
    for (const DwellPoint& d : p->points) total += d.dwell_s;
    return sample(start, std::min(total, remaining), step_s, [&](double tau) {
      double end = 0.0;
      for (const DwellPoint& d : p->points) {
        end += d.dwell_s;
        if (tau < end) return d.at;
      }
      return p->points.back().at;
    });
  }
  if (const auto* s = std::get_if<StepTrajectory>(&tc.trajectory)) {
    return sample(start, remaining, step_s,
                  [&](double tau) { return tau < s->at_s ? s->from : s->to; });
  }
  if (const auto* s = std::get_if<SinusoidTrajectory>(&tc.trajectory)) {
    return sample(start, remaining, step_s, [&](double tau) {
      const double phase = std::sin(2.0 * std::numbers::pi * tau / s->period_s);
      return SiteDeg{s->centre.az_deg + s->amplitude_az_deg * phase,
                     s->centre.el_deg + s->amplitude_el_deg * phase};
    });
  }
  if (const auto* s = std::get_if<ScanTrajectory>(&tc.trajectory)) {
    return sample(start, std::min(s->duration_s, remaining), step_s, [&](double tau) {
      return SiteDeg{s->start.az_deg + s->rate_az_deg_s * tau,
                     s->start.el_deg + s->rate_el_deg_s * tau};
    });
  }
  if (const auto* p = std::get_if<PassTrajectory>(&tc.trajectory)) {
    ctl::OverheadPass model;
    model.altitude_m = p->altitude_km * 1e3;
    model.max_elevation_rad = p->max_elevation_deg / kDegPerRad;
    model.heading_rad = p->model_heading_deg / kDegPerRad;
    model.culmination_ns = 0;
    return sample(start, remaining, step_s, [&](double tau) {
      double from_culmination = tau - p->culmination_s;
      if (p->time_reversed) from_culmination = -from_culmination;
      const ctl::SitePointing d = ctl::pass_direction(
          model, static_cast<std::int64_t>(std::llround(from_culmination * 1e9)));
      return SiteDeg{d.az_rad * kDegPerRad, d.el_rad * kDegPerRad};
    });
  }
  return std::get<EphemerisTrajectory>(tc.trajectory).points;
}

}  // namespace zenith::bench
