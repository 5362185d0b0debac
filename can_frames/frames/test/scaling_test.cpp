// Counts and position units to radians and back, the angle ranges, the zero offset, and the
// configuration checks.
#include "can_frames/frames/scaling.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "can_frames/frames/can_config.hpp"

namespace zenith::can {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct CountsCase {
  std::uint32_t counts_per_rev;
  std::uint32_t zero_offset_counts;
  AngleRange range;
  std::uint32_t counts;
  double beta_rad;
};

TEST(EncoderScaling, CountsToRad) {
  constexpr auto kSigned = AngleRange::kPlusMinusPi;
  constexpr auto kUnsigned = AngleRange::kZeroToTwoPi;
  const double step16 = 2 * kPi / 65536;
  const CountsCase cases[] = {
      {65536, 0, kSigned, 0, 0.0},
      {65536, 0, kSigned, 16384, kPi / 2},
      {65536, 0, kSigned, 32768, kPi},  // +π is in (−π, π], −π is not
      {65536, 0, kSigned, 32769, -kPi + step16},
      {65536, 0, kSigned, 65535, -step16},
      {65536, 0, kUnsigned, 32768, kPi},
      {65536, 0, kUnsigned, 32769, kPi + step16},
      {65536, 0, kUnsigned, 65535, 2 * kPi - step16},
      {65536, 0, kSigned, 65536 + 16384, kPi / 2},  // multi-turn value: turns dropped
      {65536, 0, kSigned, 0xFFFFFFFF, -step16},
      {65536, 1000, kSigned, 1000, 0.0},  // zero offset
      {65536, 1000, kSigned, 999, -step16},
      {65536, 1000, kUnsigned, 999, 2 * kPi - step16},
      {65536, 65535, kSigned, 0, step16},  // offset across the wrap
      {65536, 65535, kSigned, 16383, kPi / 2},
      {4096, 0, kSigned, 1024, kPi / 2},  // 12 bits
      {4096, 0, kSigned, 2048, kPi},
      {4096, 0, kSigned, 2049, -kPi + 2 * kPi / 4096},
      {524288, 0, kSigned, 131072, kPi / 2},  // 19 bits
      {10000, 2500, kSigned, 0, -kPi / 2},    // not a power of two
      {10000, 0, kSigned, 5000, kPi},
      {10000, 0, kSigned, 5001, -kPi + 2 * kPi / 10000},
  };
  for (const CountsCase& c : cases) {
    const EncoderScaling s{c.counts_per_rev, c.zero_offset_counts, c.range};
    EXPECT_NEAR(encoder_counts_to_rad(s, c.counts), c.beta_rad, 1e-12)
        << c.counts_per_rev << " counts/rev, zero " << c.zero_offset_counts << ", counts "
        << c.counts;
  }
}

TEST(EncoderScaling, RadToCounts) {
  const EncoderScaling s16{};
  EXPECT_EQ(encoder_rad_to_counts(s16, 0.0), 0u);
  EXPECT_EQ(encoder_rad_to_counts(s16, kPi / 2), 16384u);
  EXPECT_EQ(encoder_rad_to_counts(s16, kPi), 32768u);
  EXPECT_EQ(encoder_rad_to_counts(s16, -kPi), 32768u);
  EXPECT_EQ(encoder_rad_to_counts(s16, -kPi / 2), 49152u);
  EXPECT_EQ(encoder_rad_to_counts(s16, 2 * kPi), 0u);
  EXPECT_EQ(encoder_rad_to_counts(s16, 101 * kPi), 32768u);
  EXPECT_EQ(encoder_rad_to_counts(s16, -1e-9), 0u);                  // rounds to 0, not 65536
  EXPECT_EQ(encoder_rad_to_counts(s16, 2 * kPi - 1e-9), 0u);         // ditto, from below
  EXPECT_EQ(encoder_rad_to_counts(s16, 0.6 * 2 * kPi / 65536), 1u);  // rounds to nearest
  const EncoderScaling offset{65536, 1000, AngleRange::kPlusMinusPi};
  EXPECT_EQ(encoder_rad_to_counts(offset, 0.0), 1000u);
  EXPECT_EQ(encoder_rad_to_counts(offset, -2 * kPi * 1001 / 65536), 65535u);
  EXPECT_EQ(encoder_rad_to_counts(offset, kNaN), 1000u);
  EXPECT_EQ(encoder_rad_to_counts(offset, std::numeric_limits<double>::infinity()), 1000u);
}

TEST(EncoderScaling, EveryCountRoundTrips) {
  for (std::uint32_t cpr : {4096u, 10000u, 65536u, 524288u}) {
    for (AngleRange range : {AngleRange::kPlusMinusPi, AngleRange::kZeroToTwoPi}) {
      const EncoderScaling s{cpr, cpr / 3, range};
      const std::uint32_t stride = cpr > 70000 ? 7 : 1;
      for (std::uint32_t counts = 0; counts < cpr; counts += stride) {
        const double beta = encoder_counts_to_rad(s, counts);
        ASSERT_EQ(encoder_rad_to_counts(s, beta), counts) << cpr << " " << counts;
        if (range == AngleRange::kPlusMinusPi) {
          ASSERT_TRUE(beta > -kPi && beta <= kPi) << beta;
        } else {
          ASSERT_TRUE(beta >= 0.0 && beta < 2 * kPi) << beta;
        }
      }
    }
  }
}

TEST(DriveScaling, PositionUnitsToRadAndBack) {
  const DriveScaling s{};
  EXPECT_DOUBLE_EQ(drive_pu_to_rad(s, 1 << 20), 2 * kPi);
  EXPECT_DOUBLE_EQ(drive_pu_to_rad(s, -(1 << 19)), -kPi);
  EXPECT_DOUBLE_EQ(drive_pu_to_rad(s, 3 << 20), 6 * kPi);  // no wrap
  EXPECT_EQ(drive_rad_to_pu(s, kPi / 2), 1 << 18);
  EXPECT_EQ(drive_rad_to_pu(s, -kPi / 2), -(1 << 18));
  EXPECT_EQ(drive_rad_to_pu(s, 0.4 * 2 * kPi / (1 << 20)), 0);  // rounds to nearest
  EXPECT_EQ(drive_rad_to_pu(s, 0.6 * 2 * kPi / (1 << 20)), 1);
  EXPECT_EQ(drive_rad_to_pu(s, 1e12), std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(drive_rad_to_pu(s, -1e12), std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(drive_rad_to_pu(s, kNaN), 0);
  for (std::int32_t pu : {std::numeric_limits<std::int32_t>::min(), -12345, -1, 0, 1, 777777,
                          std::numeric_limits<std::int32_t>::max()}) {
    EXPECT_EQ(drive_rad_to_pu(s, drive_pu_to_rad(s, pu)), pu);
  }
  const DriveScaling degrees{360};
  EXPECT_DOUBLE_EQ(drive_pu_to_rad(degrees, 90), kPi / 2);
}

TEST(DriveScaling, VelocityUnits) {
  const DriveScaling s{};
  EXPECT_DOUBLE_EQ(drive_pu_s_to_rad_s(s, 1 << 20), 2 * kPi);
  EXPECT_DOUBLE_EQ(drive_pu_s_to_rad_s(s, -(1 << 16)), -kPi / 8);
  EXPECT_EQ(drive_rad_s_to_pu_s(s, kPi / 8), 1 << 16);
  EXPECT_EQ(drive_rad_s_to_pu_s(s, -2 * kPi), -(1 << 20));
}

struct ValidateCase {
  CanConfig config;
  std::string error_start;  ///< empty: valid
};

CanConfig with(void (*edit)(CanConfig&)) {
  CanConfig c;
  edit(c);
  return c;
}

TEST(CanConfigValidation, NamesTheField) {
  const ValidateCase cases[] = {
      {CanConfig{}, ""},
      {with([](CanConfig& c) { c.encoders[1].counts_per_rev = 4095; }),
       "encoders[1].counts_per_rev: 4095 is outside 4096..524288"},
      {with([](CanConfig& c) { c.encoders[0].counts_per_rev = 524289; }),
       "encoders[0].counts_per_rev: 524289"},
      {with([](CanConfig& c) { c.encoders[0].counts_per_rev = 524288; }), ""},
      {with([](CanConfig& c) { c.encoders[2].zero_offset_counts = 65536; }),
       "encoders[2].zero_offset_counts: 65536 must be below counts_per_rev (65536)"},
      {with([](CanConfig& c) { c.encoders[2].zero_offset_counts = 65535; }), ""},
      {with([](CanConfig& c) { c.encoders[0].range = static_cast<AngleRange>(7); }),
       "encoders[0].range"},
      {with([](CanConfig& c) { c.drive.pu_per_rev = 0; }), "drive.pu_per_rev: 0 is outside"},
      {with([](CanConfig& c) { c.drive.pu_per_rev = (1u << 30) + 1; }), "drive.pu_per_rev"},
      {with([](CanConfig& c) { c.nodes.drive_nodes[1] = 0; }),
       "nodes.drive_nodes[1]: node id 0 is outside 1..127"},
      {with([](CanConfig& c) { c.nodes.encoder_nodes[2] = 128; }),
       "nodes.encoder_nodes[2]: node id 128"},
      {with([](CanConfig& c) { c.nodes.encoder_nodes[0] = 2; }),
       "nodes.encoder_nodes[0]: node id 0x02 is also drive_nodes[1]"},
      {with([](CanConfig& c) { c.nodes.drive_nodes[2] = 1; }),
       "nodes.drive_nodes[2]: node id 0x01 is also drive_nodes[0]"},
  };
  for (const ValidateCase& c : cases) {
    const std::string error = validate(c.config);
    if (c.error_start.empty()) {
      EXPECT_EQ(error, "");
    } else {
      EXPECT_EQ(error.substr(0, c.error_start.size()), c.error_start) << error;
    }
  }
}

}  // namespace
}  // namespace zenith::can
