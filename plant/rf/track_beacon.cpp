// The cubic spline through the rows' unit vectors: the moments from the tridiagonal
// system (Thomas algorithm) once, the cubic between two rows at each evaluation.
#include "plant/rf/track_beacon.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace zenith::plant::rf {

Eigen::Vector3d site_direction(double az_deg, double el_deg) noexcept {
  constexpr double kDeg = std::numbers::pi / 180.0;
  const double ce = std::cos(el_deg * kDeg);
  return {ce * std::sin(az_deg * kDeg), ce * std::cos(az_deg * kDeg), std::sin(el_deg * kDeg)};
}

TrackBeacon::TrackBeacon(const std::vector<TrackPoint>& rows) {
  if (rows.size() < 2) throw std::invalid_argument("track: at least two rows");
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const TrackPoint& p = rows[k];
    if (!std::isfinite(p.t_s) || !std::isfinite(p.az_deg) || !std::isfinite(p.el_deg)) {
      throw std::invalid_argument("track: non-finite row");
    }
    if (k > 0 && !(p.t_s > rows[k - 1].t_s)) {
      throw std::invalid_argument("track: t_s must increase strictly");
    }
    t_s_.push_back(p.t_s);
    unit_.push_back(site_direction(p.az_deg, p.el_deg));
  }
  // h_{k-1} M_{k-1} + 2 (h_{k-1} + h_k) M_k + h_k M_{k+1} = 6 (d_k − d_{k-1}), d_k the slope of
  // the chord from row k to k + 1, with parabolic run-out at the ends (M_0 = M_1,
  // M_{n-1} = M_{n-2}): a constant curvature there, as a pass has, where the natural end
  // (M = 0) would bend the first and last intervals straight.
  const std::size_t n = rows.size();
  second_.assign(n, Eigen::Vector3d::Zero());
  if (n < 3) return;
  std::vector<double> diag(n, 1.0), upper(n, 0.0);
  std::vector<Eigen::Vector3d> rhs(n, Eigen::Vector3d::Zero());
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const double h0 = t_s_[k] - t_s_[k - 1], h1 = t_s_[k + 1] - t_s_[k];
    const Eigen::Vector3d d0 = (unit_[k] - unit_[k - 1]) / h0;
    const Eigen::Vector3d d1 = (unit_[k + 1] - unit_[k]) / h1;
    const bool first = k == 1, last = k + 2 == n;
    // Forward elimination against the row above (whose upper entry multiplies M_k).
    const double w = first ? 0.0 : h0 / diag[k - 1];
    diag[k] = 2.0 * (h0 + h1) + (first ? h0 : 0.0) + (last ? h1 : 0.0) - w * upper[k - 1];
    upper[k] = last ? 0.0 : h1;
    rhs[k] = 6.0 * (d1 - d0) - w * rhs[k - 1];
  }
  for (std::size_t k = n - 2; k >= 1; --k) {
    second_[k] = (rhs[k] - upper[k] * second_[k + 1]) / diag[k];
  }
  second_.front() = second_[1];
  second_.back() = second_[n - 2];
}

Eigen::Vector3d TrackBeacon::direction_site(std::int64_t t_ns) const noexcept {
  const double t = static_cast<double>(t_ns) * 1e-9;
  if (!(t > t_s_.front())) return unit_.front();
  if (!(t < t_s_.back())) return unit_.back();
  const auto hi =
      static_cast<std::size_t>(std::upper_bound(t_s_.begin(), t_s_.end(), t) - t_s_.begin());
  const std::size_t lo = hi - 1;
  const double h = t_s_[hi] - t_s_[lo];
  const double a = (t_s_[hi] - t) / h, b = (t - t_s_[lo]) / h;
  const Eigen::Vector3d c =
      a * unit_[lo] + b * unit_[hi] +
      ((a * a * a - a) * second_[lo] + (b * b * b - b) * second_[hi]) * (h * h / 6.0);
  return c.normalized();
}

}  // namespace zenith::plant::rf
