// The drive's own feedback: an encoder on the motor shaft, behind the gear. It quantises the motor
// angle; the drive's position and velocity loops and its reported position actual (0x6064) use
// only this quantised value, so everything between the motor and the joint (backlash,
// compliance, transmission error) is invisible to the drive, as on the real mount.
//
//   counts = floor((motor_angle + zero_offset) / 2 pi * counts_per_rev)     (multi-turn, signed)
//   angle  = counts * 2 pi / counts_per_rev                                  (what the drive sees)
#pragma once

#include <cstdint>

namespace zenith::plant {

struct MotorEncoderParams {
  std::uint32_t counts_per_rev = 1u << 20;  ///< per motor revolution (20-bit absolute)
  double zero_offset_motor_rad = 0.0;       ///< added to the motor angle (homing residual x ratio)
};

/// Throws std::invalid_argument for counts_per_rev < 4 or a non-finite offset.
void validate(const MotorEncoderParams& params);

class MotorEncoder {
 public:
  /// Throws std::invalid_argument (validate()).
  explicit MotorEncoder(const MotorEncoderParams& params);

  /// Multi-turn count of a motor-shaft angle.
  std::int64_t counts(double motor_angle_rad) const noexcept;
  /// The motor angle a count stands for.
  double angle_rad(std::int64_t counts) const noexcept {
    return static_cast<double>(counts) * lsb_rad_;
  }
  /// The quantised angle the drive works with: angle_rad(counts(motor_angle_rad)).
  double read_rad(double motor_angle_rad) const noexcept {
    return angle_rad(counts(motor_angle_rad));
  }

  double lsb_rad() const noexcept { return lsb_rad_; }
  const MotorEncoderParams& params() const noexcept { return params_; }

 private:
  MotorEncoderParams params_;
  double lsb_rad_;
  double counts_per_rad_;
};

}  // namespace zenith::plant
