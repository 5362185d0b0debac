// Davenport-like turbulence by a fitted shaping filter, 1 - cos gust, drag force (see the header).
#include "plant/physics/wind_model.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace zenith::plant {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// The fit (normalised frequency, units of 2 pi U / L): zeros (the first at the origin), poles.
constexpr std::array<double, WindModel::kSections> kZeros = {0.0, 0.1171, 21.13, 395.5, -1.0};
constexpr std::array<double, WindModel::kSections> kPoles = {0.03873, 0.3219, 1.855, 34.38, 651.0};

void require(bool ok, const char* field, const char* what) {
  if (!ok) throw std::invalid_argument(fmt::format("WindParams.{}: {}", field, what));
}

}  // namespace

void validate(const WindParams& params) {
  require(std::isfinite(params.mean_speed_m_s) && params.mean_speed_m_s >= 0.0 &&
              params.mean_speed_m_s <= 60.0,
          "mean_speed_m_s", "must be in [0, 60]");
  require(std::isfinite(params.direction_rad), "direction_rad", "must be finite");
  require(std::isfinite(params.surface_drag_coefficient) &&
              params.surface_drag_coefficient >= 0.0 && params.surface_drag_coefficient <= 0.1,
          "surface_drag_coefficient", "must be in [0, 0.1]");
  require(std::isfinite(params.length_scale_m) && params.length_scale_m > 0.0, "length_scale_m",
          "must be > 0");
  require(std::isfinite(params.air_density_kg_m3) && params.air_density_kg_m3 >= 0.0,
          "air_density_kg_m3", "must be >= 0");
  require(std::isfinite(params.force_coefficient) && params.force_coefficient >= 0.0,
          "force_coefficient", "must be >= 0");
  require(std::isfinite(params.area_m2) && params.area_m2 >= 0.0, "area_m2", "must be >= 0");
  require(params.centre_of_pressure_upper_m.allFinite(), "centre_of_pressure_upper_m",
          "must be finite");
}

double davenport_psd(double f_hz, double mean_m_s, double kappa, double length_scale_m) noexcept {
  if (!(f_hz > 0.0) || !(mean_m_s > 0.0)) return 0.0;
  const double x = length_scale_m * f_hz / mean_m_s;
  return 4.0 * kappa * mean_m_s * mean_m_s * x * x / (f_hz * std::pow(1.0 + x * x, 4.0 / 3.0));
}

WindModel::WindModel(const WindParams& params, std::int64_t step_ns, std::uint64_t seed)
    : params_(params), rng_(seed) {
  validate(params);
  if (step_ns <= 0) throw std::invalid_argument("WindModel: step must be positive");

  direction_ = {std::cos(params.direction_rad), std::sin(params.direction_rad), 0.0};
  drag_factor_ = 0.5 * params.air_density_kg_m3 * params.force_coefficient * params.area_m2;
  sigma_ = std::sqrt(6.0 * params.surface_drag_coefficient) * params.mean_speed_m_s;
  speed_ = params.mean_speed_m_s;
  if (!(sigma_ > 0.0)) return;  // no turbulence: gain 0

  // Bilinear transform of each first-order factor (s + z)/(s + p) (z < 0: no zero, 1/(s + p)).
  const double dt = static_cast<double>(step_ns) * 1e-9;
  const double unit = kTwoPi * params.mean_speed_m_s / params.length_scale_m;  // rad/s per 1
  const double c = 2.0 / dt;  // s = c (1 - z^-1) / (1 + z^-1)
  for (int k = 0; k < kSections; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const double p = kPoles[i] * unit;
    Section& s = sections_[i];
    const double den = c + p;
    s.a1 = (p - c) / den;
    if (kZeros[i] >= 0.0) {
      const double z = kZeros[i] * unit;
      s.b0 = (c + z) / den;
      s.b1 = (z - c) / den;
    } else {
      s.b0 = 1.0 / den;
      s.b1 = 1.0 / den;
    }
  }
  // Output variance of the cascade for unit white input, from its state-space form
  // (x_{n+1} = A x + B u, y = C x + D u, one state per section) and the discrete Lyapunov
  // equation P = A P A^T + B B^T, solved through its Kronecker form (once, at construction).
  constexpr int n = kSections;
  Eigen::Matrix<double, n, n> a = Eigen::Matrix<double, n, n>::Zero();
  Eigen::Matrix<double, n, 1> b = Eigen::Matrix<double, n, 1>::Zero();
  Eigen::Matrix<double, 1, n> cc = Eigen::Matrix<double, 1, n>::Zero();
  double d = 1.0;
  // Section k: state x_k' = -a1 x_k + in_k, out_k = (b1 - b0 a1) x_k + b0 in_k.
  Eigen::Matrix<double, 1, n> in_c = Eigen::Matrix<double, 1, n>::Zero();  // in_k = in_c x + in_d u
  double in_d = 1.0;
  for (int k = 0; k < n; ++k) {
    const Section& s = sections_[static_cast<std::size_t>(k)];
    a.row(k) = in_c;
    a(k, k) += -s.a1;
    b(k) = in_d;
    Eigen::Matrix<double, 1, n> out_c = s.b0 * in_c;
    out_c(k) += s.b1 - s.b0 * s.a1;
    in_c = out_c;
    in_d = s.b0 * in_d;
  }
  cc = in_c;
  d = in_d;
  // vec(A P A^T) = (A kron A) vec(P) for column-major vec.
  Eigen::MatrixXd kron = Eigen::MatrixXd::Identity(n * n, n * n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) kron.block(i * n, j * n, n, n) -= a(i, j) * a;
  }
  Eigen::Matrix<double, n, n> bb = b * b.transpose();
  const Eigen::VectorXd vec_p =
      kron.fullPivLu().solve(Eigen::Map<const Eigen::VectorXd>(bb.data(), n * n));
  const Eigen::Map<const Eigen::Matrix<double, n, n>> pmat(vec_p.data());
  const double variance = (cc * pmat * cc.transpose())(0, 0) + d * d;
  gain_ = sigma_ / std::sqrt(variance);
}

double WindModel::step(std::int64_t t_ns) noexcept {
  if (gain_ > 0.0) {
    double x = rng_.normal();
    for (Section& s : sections_) {
      const double y = s.b0 * x + s.b1 * s.u1 - s.a1 * s.y1;
      s.u1 = x;
      s.y1 = y;
      x = y;
    }
    turbulence_ = gain_ * x;
  }
  gust_speed_ = 0.0;
  if (gust_.duration_ns > 0 && t_ns >= gust_.start_ns &&
      t_ns <= gust_.start_ns + gust_.duration_ns) {
    const double phase =
        static_cast<double>(t_ns - gust_.start_ns) / static_cast<double>(gust_.duration_ns);
    gust_speed_ = 0.5 * gust_.amplitude_m_s * (1.0 - std::cos(kTwoPi * phase));
  }
  speed_ = params_.mean_speed_m_s + turbulence_ + gust_speed_;
  return speed_;
}

Eigen::Vector3d WindModel::force_N() const noexcept {
  return drag_factor_ * speed_ * std::abs(speed_) * direction_;
}

}  // namespace zenith::plant
