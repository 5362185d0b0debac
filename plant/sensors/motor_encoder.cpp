// Motor-shaft encoder quantisation.
#include "plant/sensors/motor_encoder.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace zenith::plant {

void validate(const MotorEncoderParams& params) {
  if (params.counts_per_rev < 4) {
    throw std::invalid_argument("MotorEncoderParams.counts_per_rev: must be >= 4");
  }
  if (!std::isfinite(params.zero_offset_motor_rad)) {
    throw std::invalid_argument("MotorEncoderParams.zero_offset_motor_rad: must be finite");
  }
}

MotorEncoder::MotorEncoder(const MotorEncoderParams& params)
    : params_(params), lsb_rad_(0.0), counts_per_rad_(0.0) {
  validate(params);
  lsb_rad_ = 2.0 * std::numbers::pi / static_cast<double>(params.counts_per_rev);
  counts_per_rad_ = static_cast<double>(params.counts_per_rev) / (2.0 * std::numbers::pi);
}

std::int64_t MotorEncoder::counts(double motor_angle_rad) const noexcept {
  const double c = std::floor((motor_angle_rad + params_.zero_offset_motor_rad) * counts_per_rad_);
  // +-2^62 counts is ~4e12 motor revolutions at 20 bit: the clamp only guards non-finite input.
  constexpr double kLimit = 4.6e18;
  if (!(std::abs(c) < kLimit)) return 0;
  return static_cast<std::int64_t>(c);
}

}  // namespace zenith::plant
