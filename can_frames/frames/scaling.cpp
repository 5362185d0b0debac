#include "can_frames/frames/scaling.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace zenith::can {
namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;

std::int32_t saturate_to_i32(double value) noexcept {
  if (!std::isfinite(value)) return 0;
  constexpr double lo = std::numeric_limits<std::int32_t>::min();
  constexpr double hi = std::numeric_limits<std::int32_t>::max();
  return static_cast<std::int32_t>(std::nearbyint(std::clamp(value, lo, hi)));
}
}  // namespace

double encoder_counts_to_rad(const EncoderScaling& s, std::uint32_t position_counts) noexcept {
  const std::uint64_t cpr = s.counts_per_rev == 0 ? 1 : s.counts_per_rev;
  // Counts past the zero, in [0, cpr).
  const std::uint64_t k = (position_counts % cpr + cpr - s.zero_offset_counts % cpr) % cpr;
  std::int64_t signed_k = static_cast<std::int64_t>(k);
  if (s.range == AngleRange::kPlusMinusPi && 2 * k > cpr)
    signed_k -= static_cast<std::int64_t>(cpr);
  return static_cast<double>(signed_k) * kTwoPi / static_cast<double>(cpr);
}

std::uint32_t encoder_rad_to_counts(const EncoderScaling& s, double beta_rad) noexcept {
  const std::int64_t cpr = s.counts_per_rev == 0 ? 1 : s.counts_per_rev;
  if (!std::isfinite(beta_rad)) return static_cast<std::uint32_t>(s.zero_offset_counts % cpr);
  // fmod keeps the product small; rounding can still reach ±cpr, which the modulo folds.
  const double turns = std::fmod(beta_rad, kTwoPi) / kTwoPi;
  const auto k = static_cast<std::int64_t>(std::llround(turns * static_cast<double>(cpr)));
  const std::int64_t counts = ((k + s.zero_offset_counts) % cpr + cpr) % cpr;
  return static_cast<std::uint32_t>(counts);
}

double drive_pu_to_rad(const DriveScaling& s, std::int32_t position_pu) noexcept {
  return static_cast<double>(position_pu) * kTwoPi / static_cast<double>(s.pu_per_rev);
}

std::int32_t drive_rad_to_pu(const DriveScaling& s, double alpha_rad) noexcept {
  return saturate_to_i32(alpha_rad / kTwoPi * static_cast<double>(s.pu_per_rev));
}

double drive_pu_s_to_rad_s(const DriveScaling& s, std::int32_t velocity_pu_s) noexcept {
  return drive_pu_to_rad(s, velocity_pu_s);
}

std::int32_t drive_rad_s_to_pu_s(const DriveScaling& s, double velocity_rad_s) noexcept {
  return drive_rad_to_pu(s, velocity_rad_s);
}

std::string validate(const EncoderScaling& s) {
  if (s.counts_per_rev < kMinEncoderCountsPerRev || s.counts_per_rev > kMaxEncoderCountsPerRev) {
    return fmt::format("counts_per_rev: {} is outside {}..{} (12- to 19-bit single-turn)",
                       s.counts_per_rev, kMinEncoderCountsPerRev, kMaxEncoderCountsPerRev);
  }
  if (s.zero_offset_counts >= s.counts_per_rev) {
    return fmt::format("zero_offset_counts: {} must be below counts_per_rev ({})",
                       s.zero_offset_counts, s.counts_per_rev);
  }
  if (s.range != AngleRange::kPlusMinusPi && s.range != AngleRange::kZeroToTwoPi) {
    return "range: not an AngleRange";
  }
  return {};
}

std::string validate(const DriveScaling& s) {
  if (s.pu_per_rev < 1 || s.pu_per_rev > kMaxDrivePuPerRev) {
    return fmt::format("pu_per_rev: {} is outside 1..{}", s.pu_per_rev, kMaxDrivePuPerRev);
  }
  return {};
}

}  // namespace zenith::can
