#include "bench/oracle/scan_centre.hpp"

#include <cstddef>
#include <stdexcept>

namespace zenith::bench {

std::vector<ScanCentre> scan_centres(std::span<const std::int64_t> t_ns,
                                     std::span<const Eigen::Vector3d> boresight,
                                     std::int64_t period_ns, std::int64_t max_gap_ns) {
  if (t_ns.size() != boresight.size()) {
    throw std::invalid_argument("scan_centres: as many times as directions are needed");
  }
  if (period_ns <= 0) throw std::invalid_argument("scan_centres: the period must be > 0");
  const std::size_t n = t_ns.size();
  std::vector<ScanCentre> out(n);
  // Gaps between consecutive samples, as a prefix count of those over max_gap_ns.
  std::vector<std::size_t> gaps_before(n + 1, 0);
  for (std::size_t i = 1; i < n; ++i) {
    gaps_before[i + 1] = gaps_before[i] + (t_ns[i] - t_ns[i - 1] > max_gap_ns ? 1 : 0);
  }
  const std::int64_t half = period_ns / 2;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t lo = 0, hi = 0;  // the window is [lo, hi)
  for (std::size_t i = 0; i < n; ++i) {
    while (hi < n && t_ns[hi] <= t_ns[i] + half) sum += boresight[hi++];
    while (t_ns[lo] < t_ns[i] - half) sum -= boresight[lo++];
    const bool whole = t_ns[i] - half >= t_ns.front() && t_ns[i] + half <= t_ns.back();
    // No gap between the window's samples, nor between its edges and its first and last.
    const bool no_gap = gaps_before[hi] - gaps_before[lo + 1] == 0 &&
                        t_ns[lo] - (t_ns[i] - half) <= max_gap_ns &&
                        (t_ns[i] + half) - t_ns[hi - 1] <= max_gap_ns;
    if (whole && no_gap && sum.norm() > 0.0) out[i] = {true, sum.normalized()};
  }
  return out;
}

}  // namespace zenith::bench
