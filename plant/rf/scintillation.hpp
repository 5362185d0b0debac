// Tropospheric amplitude scintillation as a first-order Gauss-Markov process in dB
// (docs/plant-rf.md, "Scintillation"): stationary, standard deviation σ, spectrum flat below the
// corner f_c and falling as f⁻² above it. Discretised exactly for any step:
//   x_k = a x_{k−1} + σ √(1 − a²) w_k,  a = exp(−2π f_c Δt),  w_k ~ N(0, 1),
// started from the stationary law, so var(x) = σ² at every step whatever Δt.
#pragma once

#include <cstdint>

#include "plant/sensors/deterministic_random.hpp"

namespace zenith::plant::rf {

class Scintillation {
 public:
  /// σ = 0 gives 0 at every step (the draws are taken all the same).
  Scintillation(double sigma_db, double corner_hz, std::uint64_t seed) noexcept;

  /// The value after a step of dt_s (> 0); one normal deviate per call. Never allocates.
  double step(double dt_s) noexcept;
  double value_db() const noexcept { return x_db_; }

 private:
  Rng rng_;
  double sigma_db_;
  double corner_hz_;
  double x_db_;
  double dt_cached_s_ = -1.0;  ///< a and its gain for this step, recomputed when Δt changes
  double a_ = 0.0;
  double gain_ = 0.0;
};

}  // namespace zenith::plant::rf
