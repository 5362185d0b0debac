#include "bench/run/fixed_format.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace zenith::bench {
namespace {

std::string fast(double value, int precision) { return fmt::format("{}", Fixed{value, precision}); }
std::string reference(double value, int precision) {
  return fmt::format("{:.{}f}", value, precision);
}

TEST(FixedFormat, WritesWhatFmtWritesForRandomValuesOfEveryMagnitude) {
  std::uint64_t x = 0x9E3779B97F4A7C15ULL;
  const auto next = [&] {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    return x;
  };
  int compared = 0;
  for (int k = 0; k < 300000; ++k) {
    // A random mantissa and sign at a random binary exponent from 2^-60 to 2^34 (past the fast
    // path's 2^33, which fmt then writes itself).
    const std::uint64_t r = next();
    const std::uint64_t exponent = 1023 - 60 + (r % 95);
    const std::uint64_t bits = (r & (1ULL << 63)) | (exponent << 52) | (next() >> 12);
    const double value = std::bit_cast<double>(bits);
    const int precision = static_cast<int>(next() % 10);
    ASSERT_EQ(fast(value, precision), reference(value, precision))
        << std::hexfloat << value << " at precision " << precision;
    ++compared;
  }
  EXPECT_EQ(compared, 300000);
}

TEST(FixedFormat, RoundsExactTiesToEvenAsFmtDoes) {
  // Dyadic values whose decimal expansion ends in a 5 just past the last digit written.
  for (int precision = 0; precision <= 9; ++precision) {
    for (int n = 1; n <= 40; ++n) {
      for (const double m : {1.0, 3.0, 5.0, 7.0, 1023.0}) {
        const double value = std::ldexp(m, -n);
        EXPECT_EQ(fast(value, precision), reference(value, precision)) << value;
        EXPECT_EQ(fast(-value, precision), reference(-value, precision)) << -value;
      }
    }
    for (const double value : {0.5, 1.5, 2.5, 0.125, 0.375, 2.675, 1.005, 0.0009765625}) {
      EXPECT_EQ(fast(value, precision), reference(value, precision)) << value;
    }
  }
  EXPECT_EQ(fast(0.5, 0), "0");
  EXPECT_EQ(fast(1.5, 0), "2");
  EXPECT_EQ(fast(0.0009765625, 9), "0.000976562");
}

TEST(FixedFormat, ZerosSubnormalsAndWhatFmtWritesItself) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int precision = 0; precision <= 9; ++precision) {
    for (const double value : {0.0, -0.0, 5e-324, -5e-324, 1e-300, -1e-12, 8589934591.999999,
                               8589934592.0, -8589934592.5, 1e20, -1e300, inf, -inf, nan, -nan}) {
      EXPECT_EQ(fast(value, precision), reference(value, precision)) << value;
    }
  }
  EXPECT_EQ(fast(-1e-12, 6), "-0.000000");
  EXPECT_EQ(fast(nan, 6), "nan");
}

TEST(FixedFormat, TheFastPathEndsBelowTwoToThe33) {
  EXPECT_TRUE(fits_fixed(8589934591.0, 9));
  EXPECT_FALSE(fits_fixed(8589934592.0, 9));
  EXPECT_FALSE(fits_fixed(std::numeric_limits<double>::quiet_NaN(), 3));
  EXPECT_FALSE(fits_fixed(1.0, 10));
  char text[48];
  const char* end = write_fixed(text, -12.3456789, 4);
  EXPECT_EQ(std::string(static_cast<const char*>(text), end), "-12.3457");
}

}  // namespace
}  // namespace zenith::bench
