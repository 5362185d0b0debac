// Wind on the reflector: mean speed + turbulence + a discrete gust (fault timeline), turned into a
// drag force at the reflector's centre of pressure.
//
// Turbulence: the along-wind gust u(t) with Davenport's spectrum (Davenport 1961; Simiu & Scanlan,
// "Wind Effects on Structures", the along-wind spectrum):
//   f S(f) / (kappa U^2) = 4 x^2 / (1 + x^2)^(4/3),   x = L f / U,   var(u) = 6 kappa U^2
// with U the mean speed, kappa the surface drag coefficient (0.005 open country) and L = 1200 m.
// A rational spectrum cannot have Davenport's slopes (+1 below the peak, -5/3 above) exactly, so
// white noise goes through a fitted shaping filter, in normalised frequency (s in units of
// 2 pi U / L):
//   H(s) = K s (s + 0.1171)(s + 21.13)(s + 395.5)
//          / ((s + 0.03873)(s + 0.3219)(s + 1.855)(s + 34.38)(s + 651))
// whose |H|^2 is within +-14% (rms 4%) of Davenport's shape for x in [0.03, 3000] (least squares
// of the log ratio on a log grid; the fit is in docs/plant-model.md). Beyond x = 3000 (~12 Hz at
// 5 m/s) it falls as f^-2 instead of f^-5/3; below x = 0.03 it has less than 0.1% of the
// variance. Each factor is discretised with the bilinear transform at the physics step, and K is
// set so that the DISCRETE filter's output variance is exactly 6 kappa U^2 (discrete Lyapunov
// equation), whatever the step.
//
// Gust (fault): a "1 - cos" gust of the given amplitude and duration, the discrete-gust shape of
// wind-turbine and aircraft gust standards: v_g = A/2 (1 - cos(2 pi (t - t0) / D)) in [t0, t0+D].
//
// Force: F = 1/2 rho C_F A v|v| along the wind direction (horizontal, towards azimuth
// direction_rad), applied at the centre of pressure (upper frame). C_F and A are constant: the
// real coefficient depends on the reflector's attitude to the wind (wind-tunnel tables), which
// this model leaves out.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "plant/sensors/deterministic_random.hpp"

namespace zenith::plant {

struct WindParams {
  double mean_speed_m_s = 5.0;              ///< at reflector height; 0 = no wind
  double direction_rad = 0.0;               ///< azimuth the wind blows towards, from x to y
  double surface_drag_coefficient = 0.005;  ///< Davenport kappa; 0 = no turbulence
  double length_scale_m = 1200.0;           ///< Davenport L
  double air_density_kg_m3 = 1.225;         ///< ISA sea level
  double force_coefficient = 1.4;           ///< reflector drag coefficient C_F
  double area_m2 = 0.785;                   ///< reflector aperture area (1 m dish)
  Eigen::Vector3d centre_of_pressure_upper_m{0.0, 0.0, 0.10};
};

/// Range checks; throws std::invalid_argument naming the field ("WindParams.<field>: ...").
void validate(const WindParams& params);

/// A discrete gust from the fault timeline: extra speed A/2 (1 - cos) over [start, start + D].
struct WindGust {
  double amplitude_m_s = 0.0;
  std::int64_t start_ns = 0;
  std::int64_t duration_ns = 0;
};

/// Davenport's along-wind spectrum S(f), (m/s)^2 / Hz.
double davenport_psd(double f_hz, double mean_m_s, double kappa, double length_scale_m) noexcept;

class WindModel {
 public:
  /// Throws std::invalid_argument for out-of-range parameters.
  WindModel(const WindParams& params, std::int64_t step_ns, std::uint64_t seed);

  void set_gust(const WindGust& gust) noexcept { gust_ = gust; }
  /// Wind speed over the step that starts at t_ns (draws one white-noise sample), m/s.
  double step(std::int64_t t_ns) noexcept;

  double speed_m_s() const noexcept { return speed_; }
  double turbulence_m_s() const noexcept { return turbulence_; }
  double gust_m_s() const noexcept { return gust_speed_; }
  /// The drag force at the current speed, base frame, N.
  Eigen::Vector3d force_N() const noexcept;
  /// Unit vector the wind blows along, base frame.
  const Eigen::Vector3d& direction_base() const noexcept { return direction_; }
  /// F / (v |v|) = 1/2 rho C_F A, N s^2 / m^2.
  double drag_factor() const noexcept { return drag_factor_; }
  /// The configured turbulence standard deviation sqrt(6 kappa) U, m/s.
  double turbulence_sigma_m_s() const noexcept { return sigma_; }
  const WindParams& params() const noexcept { return params_; }

  static constexpr int kSections = 5;

 private:
  struct Section {  // y_n = b0 u_n + b1 u_{n-1} - a1 y_{n-1}
    double b0 = 1, b1 = 0, a1 = 0, u1 = 0, y1 = 0;
  };
  WindParams params_;
  Rng rng_;
  std::array<Section, kSections> sections_{};
  double gain_ = 0.0;
  double sigma_ = 0.0;
  double drag_factor_ = 0.0;
  Eigen::Vector3d direction_;
  WindGust gust_{};
  double speed_ = 0.0, turbulence_ = 0.0, gust_speed_ = 0.0;
};

}  // namespace zenith::plant
