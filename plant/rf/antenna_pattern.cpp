// The tapered-aperture pattern, its table and its landmarks (half power, first null, first
// sidelobe), found once at construction.
#include "plant/rf/antenna_pattern.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace zenith::plant::rf {
namespace {

constexpr double kSpeedOfLight_m_s = 299'792'458.0;
constexpr double kSmallU = 1e-6;  // below: the series' first terms (Λ1, Λ2 → 1)

// The root of f in [a, b] (f(a), f(b) of opposite signs), by bisection to the last bit.
template <class F>
double bisect(F f, double a, double b) {
  const bool a_positive = f(a) > 0.0;
  for (int k = 0; k < 200 && b - a > 1e-15 * b; ++k) {
    const double m = 0.5 * (a + b);
    ((f(m) > 0.0) == a_positive ? a : b) = m;
  }
  return 0.5 * (a + b);
}

}  // namespace

double pattern_field(double u, double pedestal) noexcept {
  const double c = pedestal;
  const double norm = c + 0.5 * (1.0 - c);
  if (std::abs(u) < kSmallU) {
    // Λ1 ≈ 1 − u²/8, Λ2 ≈ 1 − u²/12.
    return (c * (1.0 - u * u / 8.0) + 0.5 * (1.0 - c) * (1.0 - u * u / 12.0)) / norm;
  }
  const double l1 = 2.0 * std::cyl_bessel_j(1.0, u) / u;
  const double l2 = 8.0 * std::cyl_bessel_j(2.0, u) / (u * u);
  return (c * l1 + 0.5 * (1.0 - c) * l2) / norm;
}

double pattern_field_slope(double u, double pedestal) noexcept {
  const double c = pedestal;
  const double norm = c + 0.5 * (1.0 - c);
  if (std::abs(u) < kSmallU) return (-c * u / 4.0 - 0.5 * (1.0 - c) * u / 6.0) / norm;
  const double d1 = -2.0 * std::cyl_bessel_j(2.0, u) / u;
  const double d2 = -8.0 * std::cyl_bessel_j(3.0, u) / (u * u);
  return (c * d1 + 0.5 * (1.0 - c) * d2) / norm;
}

AntennaPattern::AntennaPattern(const AntennaParams& params)
    : wavelength_m_(kSpeedOfLight_m_s / params.frequency_hz),
      u_per_sin_(std::numbers::pi * params.diameter_m / wavelength_m_),
      pedestal_(std::pow(10.0, -params.edge_taper_db / 20.0)),
      peak_gain_dbi_(10.0 * std::log10(params.aperture_efficiency * u_per_sin_ * u_per_sin_)) {
  if (!(params.diameter_m > 0.0) || !(params.frequency_hz > 0.0) ||
      !(params.edge_taper_db >= 0.0) || !(params.aperture_efficiency > 0.0)) {
    throw std::invalid_argument(
        "antenna: diameter, frequency and efficiency must be > 0, the edge taper >= 0");
  }
  const auto n = static_cast<std::size_t>(std::lround(kTableEndU / kTableStepU)) + 1;
  value_.resize(n);
  slope_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double u = static_cast<double>(k) * kTableStepU;
    value_[k] = pattern_field(u, pedestal_);
    slope_[k] = pattern_field_slope(u, pedestal_);
  }
  // Landmarks in u from the exact field: the main lobe falls monotonically to its null, the
  // first sidelobe peaks where the slope vanishes again.
  const double c = pedestal_;
  const auto e = [c](double u) { return pattern_field(u, c); };
  double null_u = 0.0;
  for (double u = kTableStepU; null_u == 0.0 && u < kTableEndU; u += kTableStepU) {
    if (e(u) <= 0.0) null_u = bisect(e, u - kTableStepU, u);
  }
  const double half_u = bisect([&](double u) { return e(u) * e(u) - 0.5; }, 0.0, null_u);
  const auto slope = [c](double u) { return pattern_field_slope(u, c); };
  double lobe_u = 0.0;
  for (double u = null_u + kTableStepU; lobe_u == 0.0 && u < kTableEndU; u += kTableStepU) {
    if (slope(u) >= 0.0) lobe_u = bisect(slope, u - kTableStepU, u);
  }
  const auto angle = [this](double u) { return std::asin(std::min(1.0, u / u_per_sin_)); };
  hpbw_rad_ = 2.0 * angle(half_u);
  first_null_rad_ = angle(null_u);
  first_sidelobe_rad_ = angle(lobe_u);
  first_sidelobe_db_ = 20.0 * std::log10(std::abs(e(lobe_u)));
}

double AntennaPattern::field(double u) const noexcept {
  if (!(u < kTableEndU)) return pattern_field(u, pedestal_);
  const double x = u / kTableStepU;
  const auto k = static_cast<std::size_t>(x);
  const double s = x - static_cast<double>(k);
  // Cubic Hermite on [k, k + 1] with the exact slopes (per unit of x: slope × step).
  const double s2 = s * s;
  const double s3 = s2 * s;
  const double h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
  const double h10 = s3 - 2.0 * s2 + s;
  const double h01 = -2.0 * s3 + 3.0 * s2;
  const double h11 = s3 - s2;
  return h00 * value_[k] + h10 * kTableStepU * slope_[k] + h01 * value_[k + 1] +
         h11 * kTableStepU * slope_[k + 1];
}

double AntennaPattern::gain_db(double off_axis_rad) const noexcept {
  const double theta = std::abs(off_axis_rad);
  if (!(theta < 0.5 * std::numbers::pi)) return kFloorDb;
  const double amplitude = std::abs(field(u_per_sin_ * std::sin(theta)));
  constexpr double kFloorAmplitude = 1e-5;  // 10^(kFloorDb / 20)
  if (!(amplitude > kFloorAmplitude)) return kFloorDb;
  return 20.0 * std::log10(amplitude);
}

}  // namespace zenith::plant::rf
