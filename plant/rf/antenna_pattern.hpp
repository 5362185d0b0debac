// The antenna's far-field pattern (docs/plant-rf.md, "Pattern"): a circular aperture of diameter
// D illuminated by C + (1 − C)(1 − ρ²) (a parabolic taper on a pedestal C, ρ the radius / (D/2)),
// whose field pattern is
//   E(u) = [C Λ1(u) + (1 − C)/2 Λ2(u)] / [C + (1 − C)/2],  u = π D sin θ / λ,
//   Λ1(u) = 2 J1(u)/u,  Λ2(u) = 8 J2(u)/u²,
// normalised to 1 on axis: a main lobe, real nulls and sidelobes. gain_db(θ) = 20 log10 |E|,
// relative to the peak. The pattern is tabulated at construction (cubic Hermite in u with the
// exact derivatives), so an evaluation costs a table look-up and a logarithm.
#pragma once

#include <vector>

#include "plant/rf/rf_params.hpp"

namespace zenith::plant::rf {

/// E(u) for the pedestal C, from the Bessel functions directly (the reference of the table).
double pattern_field(double u, double pedestal) noexcept;
/// dE/du: Λ1' = −2 J2(u)/u, Λ2' = −8 J3(u)/u².
double pattern_field_slope(double u, double pedestal) noexcept;

class AntennaPattern {
 public:
  /// Below this (relative to the peak) the gain is clamped: a null, or behind the reflector.
  static constexpr double kFloorDb = -100.0;
  /// The table covers u in [0, kTableEndU] (about 12 sidelobes); beyond it E is evaluated
  /// directly.
  static constexpr double kTableEndU = 40.0;
  static constexpr double kTableStepU = 0.02;

  /// Throws std::invalid_argument for a non-positive diameter or frequency or a taper < 0.
  explicit AntennaPattern(const AntennaParams& params);

  /// Gain relative to the peak at off_axis_rad from the axis: 0 on axis, kFloorDb at or beyond
  /// 90° (no back lobe). Never allocates or throws.
  double gain_db(double off_axis_rad) const noexcept;
  /// The field E at u (table inside it, Bessel functions beyond).
  double field(double u) const noexcept;

  double half_power_beamwidth_rad() const noexcept { return hpbw_rad_; }
  double first_null_rad() const noexcept { return first_null_rad_; }  ///< off axis
  double first_sidelobe_rad() const noexcept { return first_sidelobe_rad_; }
  double first_sidelobe_db() const noexcept { return first_sidelobe_db_; }
  /// 10 log10(η (π D / λ)²): the peak gain over isotropic.
  double peak_gain_dbi() const noexcept { return peak_gain_dbi_; }
  double wavelength_m() const noexcept { return wavelength_m_; }
  double pedestal() const noexcept { return pedestal_; }
  /// π D / λ: u = this × sin θ.
  double u_per_sin() const noexcept { return u_per_sin_; }

 private:
  double wavelength_m_;
  double u_per_sin_;
  double pedestal_;
  double peak_gain_dbi_;
  std::vector<double> value_;  ///< E at k × kTableStepU
  std::vector<double> slope_;  ///< dE/du there
  double hpbw_rad_ = 0.0;
  double first_null_rad_ = 0.0;
  double first_sidelobe_rad_ = 0.0;
  double first_sidelobe_db_ = 0.0;
};

}  // namespace zenith::plant::rf
