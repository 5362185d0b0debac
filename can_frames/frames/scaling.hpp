// From the integers on the bus to joint angles in radians.
//
// Encoders (CiA 406, upper joints β): single-turn, counts_per_rev counts per revolution (object
// 0x6001; 65536 = 16 bits is the commonest real value, 2^12..2^19 exist). The count read at
// β = 0 is zero_offset_counts; counts grow with β. A count at or above counts_per_rev (a
// multi-turn value) is taken modulo counts_per_rev. β comes back in the configured range:
//   kPlusMinusPi: (−π, π]  (default; continuous through the working range around β ≈ 0.6 rad)
//   kZeroToTwoPi: [0, 2π)
//
// Drives (CiA 402, lower joints α): position units (pu) per joint revolution, after the
// gearbox (default 2^20), no offset (the drive's homing defines α = 0), not wrapped: the i32
// position counts turns. Velocities are position units per second.
//
// Conversions are noexcept and allocation-free. Angles to integers round to nearest; a
// non-finite angle gives zero_offset_counts (encoders) or 0 (drives), and drive values
// saturate at the i32 range.
#pragma once

#include <cstdint>
#include <string>

namespace zenith::can {

enum class AngleRange : std::uint8_t {
  kPlusMinusPi,  ///< (−π, π]
  kZeroToTwoPi,  ///< [0, 2π)
};

inline constexpr std::uint32_t kMinEncoderCountsPerRev = 1u << 12;
inline constexpr std::uint32_t kMaxEncoderCountsPerRev = 1u << 19;
inline constexpr std::uint32_t kMaxDrivePuPerRev = 1u << 30;

struct EncoderScaling {
  std::uint32_t counts_per_rev = 1u << 16;  ///< 0x6001; 4096..524288 (12..19 bits)
  std::uint32_t zero_offset_counts = 0;     ///< count at β = 0; < counts_per_rev
  AngleRange range = AngleRange::kPlusMinusPi;
};

struct DriveScaling {
  std::uint32_t pu_per_rev = 1u << 20;  ///< position units per joint revolution; 1..2^30
};

/// β of a position value, in the configured range.
double encoder_counts_to_rad(const EncoderScaling& scaling, std::uint32_t position_counts) noexcept;
/// The position value an encoder reads at β (any finite angle; wrapped to one revolution).
std::uint32_t encoder_rad_to_counts(const EncoderScaling& scaling, double beta_rad) noexcept;

double drive_pu_to_rad(const DriveScaling& scaling, std::int32_t position_pu) noexcept;
std::int32_t drive_rad_to_pu(const DriveScaling& scaling, double alpha_rad) noexcept;
double drive_pu_s_to_rad_s(const DriveScaling& scaling, std::int32_t velocity_pu_s) noexcept;
std::int32_t drive_rad_s_to_pu_s(const DriveScaling& scaling, double velocity_rad_s) noexcept;

/// Empty when usable, otherwise a message naming the field ("counts_per_rev: ...").
std::string validate(const EncoderScaling& scaling);
std::string validate(const DriveScaling& scaling);

}  // namespace zenith::can
