// The plant's RNG: reference values, reproducibility, independence of streams, and the statistics
// of the uniform and normal deviates.
#include "plant/sensors/deterministic_random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace zenith::plant {
namespace {

TEST(SplitMix64, MatchesTheReferenceSequence) {
  // First outputs of Vigna's splitmix64.c for seed 0.
  SplitMix64 mix(0);
  EXPECT_EQ(mix.next(), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(mix.next(), 0x6E789E6AA1B965F4ULL);
  EXPECT_EQ(mix.next(), 0x06C45D188009454FULL);
}

TEST(Rng, SameSeedSameStreamDifferentSeedDifferentStream) {
  Rng a(1234);
  Rng b(1234);
  Rng c(1235);
  int equal_to_c = 0;
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    equal_to_c += x == c.next_u64();
  }
  EXPECT_EQ(equal_to_c, 0);
}

TEST(Rng, StreamSeedsAreDistinct) {
  std::vector<std::uint64_t> seeds;
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    for (std::uint64_t id = 0; id < 16; ++id) seeds.push_back(stream_seed(seed, id));
  }
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    for (std::size_t j = i + 1; j < seeds.size(); ++j) EXPECT_NE(seeds[i], seeds[j]);
  }
}

TEST(DeterministicLog, AgreesWithTheLibraryLogToFourUlp) {
  Rng rng(7);
  for (int i = 0; i < 200000; ++i) {
    // Log-uniform over 1e-300 .. 1e300, plus the region near 1 where cancellation bites.
    const double x = i % 2 == 0 ? std::exp((rng.uniform01() - 0.5) * 1380.0)
                                : 1.0 + (rng.uniform01() - 0.5) * 1e-3;
    const double expected = std::log(x);
    const double ulp = std::nextafter(std::abs(expected), std::numeric_limits<double>::infinity()) -
                       std::abs(expected);
    ASSERT_LE(std::abs(deterministic_log(x) - expected), 4.0 * ulp + 1e-300) << "x = " << x;
  }
  EXPECT_EQ(deterministic_log(1.0), 0.0);
  EXPECT_TRUE(std::isinf(deterministic_log(0.0)));
  EXPECT_TRUE(std::isnan(deterministic_log(-1.0)));
}

TEST(Rng, UniformHasTheMomentsOfU01) {
  Rng rng(99);
  constexpr int kN = 400000;
  double sum = 0.0;
  double sum2 = 0.0;
  double lo = 1.0;
  double hi = 0.0;
  for (int i = 0; i < kN; ++i) {
    const double u = rng.uniform01();
    sum += u;
    sum2 += u * u;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  const double mean = sum / kN;
  EXPECT_NEAR(mean, 0.5, 0.002);
  EXPECT_NEAR(sum2 / kN - mean * mean, 1.0 / 12.0, 0.001);
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 1.0);
}

TEST(Rng, NormalHasTheMomentsAndTailsOfN01) {
  Rng rng(2024);
  constexpr int kN = 1000000;
  double sum = 0.0;
  double sum2 = 0.0;
  double sum4 = 0.0;
  int within_1 = 0;
  int beyond_3 = 0;
  for (int i = 0; i < kN; ++i) {
    const double x = rng.normal();
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
    within_1 += std::abs(x) < 1.0;
    beyond_3 += std::abs(x) > 3.0;
  }
  EXPECT_NEAR(sum / kN, 0.0, 0.005);
  EXPECT_NEAR(sum2 / kN, 1.0, 0.005);
  EXPECT_NEAR(sum4 / kN, 3.0, 0.05);                                 // kurtosis
  EXPECT_NEAR(static_cast<double>(within_1) / kN, 0.682689, 0.002);  // erf(1/sqrt2)
  EXPECT_NEAR(static_cast<double>(beyond_3) / kN, 0.0026998, 0.0003);
}

// Golden values: a change of generator, seeding or sampling changes every plant trajectory, so it
// must be deliberate (update these and say so in the change).
TEST(Rng, GoldenValues) {
  Rng rng(42);
  EXPECT_EQ(rng.next_u64(), 0x15780B2E0C2EC716ULL);
  EXPECT_EQ(rng.normal(), -0x1.04ff9bfe3c5b2p+0);
  EXPECT_EQ(rng.normal(), 0x1.844ade4f56cb7p+0);
}

}  // namespace
}  // namespace zenith::plant
