#include "plant/rf/scintillation.hpp"

#include <cmath>
#include <numbers>

namespace zenith::plant::rf {

Scintillation::Scintillation(double sigma_db, double corner_hz, std::uint64_t seed) noexcept
    : rng_(seed), sigma_db_(sigma_db), corner_hz_(corner_hz), x_db_(0.0) {
  x_db_ = rng_.normal(sigma_db_);
}

double Scintillation::step(double dt_s) noexcept {
  if (dt_s != dt_cached_s_) {
    dt_cached_s_ = dt_s;
    a_ = std::exp(-2.0 * std::numbers::pi * corner_hz_ * dt_s);
    gain_ = sigma_db_ * std::sqrt(1.0 - a_ * a_);
  }
  x_db_ = a_ * x_db_ + gain_ * rng_.normal();
  return x_db_;
}

}  // namespace zenith::plant::rf
