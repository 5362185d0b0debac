// Upper absolute encoder: latency, periodic errors, noise, quantisation, faults (see the header).
#include "plant/sensors/upper_encoder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace zenith::plant {
namespace {

void check(bool ok, const char* field, const char* what) {
  if (!ok) throw std::invalid_argument(fmt::format("UpperEncoderParams.{}: {}", field, what));
}

}  // namespace

void validate(const UpperEncoderParams& params) {
  check(params.resolution_bits >= 12 && params.resolution_bits <= 19, "resolution_bits",
        "must be in 12..19");
  check(std::isfinite(params.zero_offset_rad), "zero_offset_rad", "must be finite");
  check(std::isfinite(params.noise_sigma_rad) && params.noise_sigma_rad >= 0.0, "noise_sigma_rad",
        "must be >= 0");
  check(std::isfinite(params.eccentricity_rad) && params.eccentricity_rad >= 0.0,
        "eccentricity_rad", "must be >= 0");
  check(std::isfinite(params.eccentricity_phase_rad), "eccentricity_phase_rad", "must be finite");
  check(std::isfinite(params.second_harmonic_rad) && params.second_harmonic_rad >= 0.0,
        "second_harmonic_rad", "must be >= 0");
  check(std::isfinite(params.second_harmonic_phase_rad), "second_harmonic_phase_rad",
        "must be finite");
  check(std::isfinite(params.mounting_offset_m) && params.mounting_offset_m >= 0.0,
        "mounting_offset_m", "must be >= 0");
  check(std::isfinite(params.mounting_offset_phase_rad), "mounting_offset_phase_rad",
        "must be finite");
  check(std::isfinite(params.mounting_tilt_rad) && params.mounting_tilt_rad >= 0.0 &&
            params.mounting_tilt_rad <= 0.5,
        "mounting_tilt_rad", "must be in [0, 0.5]");
  check(std::isfinite(params.mounting_tilt_phase_rad), "mounting_tilt_phase_rad", "must be finite");
  check(std::isfinite(params.coupling_radius_m) && params.coupling_radius_m >= 1e-3,
        "coupling_radius_m", "must be >= 0.001");
  check(params.mounting_offset_m <= 0.1 * params.coupling_radius_m, "mounting_offset_m",
        "must be at most a tenth of coupling_radius_m (the error's first-order model)");
  check(params.latency_ns >= 0, "latency_ns", "must be >= 0");
  check(params.latency_jitter_ns >= 0, "latency_jitter_ns", "must be >= 0");
  check(std::isfinite(params.clock_drift_ppm), "clock_drift_ppm", "must be finite");
}

std::uint32_t single_turn_counts(double angle_rad, std::uint32_t counts_per_rev) noexcept {
  if (!std::isfinite(angle_rad)) return 0;
  const double cpr = static_cast<double>(counts_per_rev);
  const double turns = angle_rad / (2.0 * std::numbers::pi);
  const double fraction = turns - std::floor(turns);  // [0, 1]
  auto counts = static_cast<std::uint64_t>(std::floor(fraction * cpr));
  return static_cast<std::uint32_t>(counts % counts_per_rev);
}

UpperEncoder::UpperEncoder(const UpperEncoderParams& params, const JointHistory& history, int leg,
                           std::uint64_t seed)
    : params_(params),
      history_(&history),
      leg_(leg),
      rng_(seed),
      counts_per_rev_(0),
      lsb_rad_(0.0) {
  validate(params);
  if (leg < 0 || leg >= kHistoryLegs) throw std::invalid_argument("UpperEncoder: leg out of range");
  counts_per_rev_ = std::uint32_t{1} << params.resolution_bits;
  lsb_rad_ = 2.0 * std::numbers::pi / static_cast<double>(counts_per_rev_);
  // a sin(n b + phi) = a cos(phi) sin(n b) + a sin(phi) cos(n b)
  const auto add = [](double a, double phi, double& s, double& c) {
    s += a * std::cos(phi);
    c += a * std::sin(phi);
  };
  add(params.eccentricity_rad, params.eccentricity_phase_rad, s1_, c1_);
  add(params.mounting_offset_m / params.coupling_radius_m, params.mounting_offset_phase_rad, s1_,
      c1_);
  add(params.second_harmonic_rad, params.second_harmonic_phase_rad, s2_, c2_);
  add(0.25 * params.mounting_tilt_rad * params.mounting_tilt_rad,
      2.0 * params.mounting_tilt_phase_rad, s2_, c2_);
}

double UpperEncoder::periodic_error_rad(double beta_rad) const noexcept {
  const double s = std::sin(beta_rad);
  const double c = std::cos(beta_rad);
  return s1_ * s + c1_ * c + s2_ * (2.0 * s * c) + c2_ * (c * c - s * s);
}

std::uint32_t UpperEncoder::position_counts(std::int64_t transmit_ns) noexcept {
  // Always the same three draws, whatever the faults.
  const double jitter_ns = rng_.uniform(-1.0, 1.0) * static_cast<double>(params_.latency_jitter_ns);
  const double noise_rad = rng_.normal(params_.noise_sigma_rad);
  const double burst_rad = rng_.normal(std::max(faults_.extra_noise_sigma_rad, 0.0));

  if (faults_.stuck && has_transmitted_) {
    last_.transmit_ns = transmit_ns;
    last_.stuck = true;
    return last_.counts;
  }
  const double latency_ns =
      static_cast<double>(params_.latency_ns) + jitter_ns +
      static_cast<double>(std::max<std::int64_t>(faults_.added_latency_ns, 0));
  const std::int64_t sample_ns = transmit_ns - static_cast<std::int64_t>(std::max(latency_ns, 0.0));
  const double beta_rad = history_->angle_rad(leg_, sample_ns);
  const double measured_rad = beta_rad + params_.zero_offset_rad + periodic_error_rad(beta_rad) +
                              noise_rad + burst_rad + faults_.jump_rad;

  last_ = {transmit_ns,
           sample_ns,
           beta_rad,
           measured_rad,
           single_turn_counts(measured_rad, counts_per_rev_),
           false};
  has_transmitted_ = true;
  return last_.counts;
}

}  // namespace zenith::plant
