// The metrics' statistics: the nearest-rank quantile is the sorted series' sample at its rank.
#include "bench/run/sample_stats.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace zenith::bench {
namespace {

TEST(SampleStats, QuantileIsTheNearestRank) {
  const std::vector<double> v = {5, 1, 4, 2, 3};
  EXPECT_EQ(quantile(v, 0.0), 1);
  EXPECT_EQ(quantile(v, 0.2), 1);   // ceil(1.0) = 1: the first
  EXPECT_EQ(quantile(v, 0.21), 2);  // ceil(1.05) = 2
  EXPECT_EQ(quantile(v, 0.5), 3);
  EXPECT_EQ(quantile(v, 0.95), 5);
  EXPECT_EQ(quantile(v, 1.0), 5);
  EXPECT_TRUE(std::isnan(quantile({}, 0.5)));
  EXPECT_EQ(quantile({7.5}, 0.99), 7.5);
}

TEST(SampleStats, QuantileAgreesWithTheSortedSeries) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> v(1 + rng() % 5000);
    for (double& x : v) x = (rng() % 4 == 0) ? std::round(normal(rng)) : normal(rng);  // ties too
    std::vector<double> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    for (const double q : {0.0, 0.5, 0.95, 0.99, 0.999, 1.0}) {
      const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
      EXPECT_EQ(quantile(v, q), sorted[std::min(i == 0 ? 0 : i - 1, v.size() - 1)])
          << "n " << v.size() << " q " << q;
    }
  }
}

}  // namespace
}  // namespace zenith::bench
