// Statistics of a series of samples as the metrics report them: NaN for an empty series.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace zenith::bench {

/// The q-quantile by the nearest-rank method: the smallest sample with at least q of them at or
/// below it.
inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  const auto rank =
      v.begin() + static_cast<std::ptrdiff_t>(std::min(i == 0 ? 0 : i - 1, v.size() - 1));
  // Only the rank's sample in its sorted place: a third of a full sort's time on a pass's series.
  std::nth_element(v.begin(), rank, v.end());
  return *rank;
}

inline double max_of(const std::vector<double>& v) {
  return v.empty() ? std::numeric_limits<double>::quiet_NaN()
                   : *std::max_element(v.begin(), v.end());
}

inline double mean_of(const std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0;
  for (const double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

inline double rms(const std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0;
  for (const double x : v) sum += x * x;
  return std::sqrt(sum / static_cast<double>(v.size()));
}

}  // namespace zenith::bench
