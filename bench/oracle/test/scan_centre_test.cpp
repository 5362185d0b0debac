// The scan centre: a circle averages to its axis, whatever its radius and phase; the ends and
// gaps give no centre.
#include "bench/oracle/scan_centre.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

namespace zenith::bench {
namespace {

constexpr std::int64_t kMs = 1'000'000;

// A cone of half-angle radius_rad about `axis`, one turn per period, sampled every step.
void circle(const Eigen::Vector3d& axis, double radius_rad, std::int64_t period_ns,
            std::int64_t step_ns, std::int64_t duration_ns, std::vector<std::int64_t>& t,
            std::vector<Eigen::Vector3d>& b) {
  const Eigen::Vector3d u = axis.unitOrthogonal();
  const Eigen::Vector3d v = axis.cross(u);
  for (std::int64_t k = 0; k * step_ns <= duration_ns; ++k) {
    const double phase =
        2.0 * M_PI * static_cast<double>(k * step_ns) / static_cast<double>(period_ns) + 0.3;
    t.push_back(k * step_ns);
    b.push_back((std::cos(radius_rad) * axis +
                 std::sin(radius_rad) * (std::cos(phase) * u + std::sin(phase) * v))
                    .normalized());
  }
}

double angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

TEST(ScanCentre, ACircleAveragesToItsAxis) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, 0.5, 0.8).normalized();
  std::vector<std::int64_t> t;
  std::vector<Eigen::Vector3d> b;
  circle(axis, 0.19 * M_PI / 180.0, 4'000 * kMs, 10 * kMs, 20'000 * kMs, t, b);
  const auto centres = scan_centres(t, b, 4'000 * kMs, 50 * kMs);
  int valid = 0;
  for (const auto& c : centres) {
    if (!c.valid) continue;
    ++valid;
    // A window of 401 samples over one period: 1/400 of the circle too many, at most.
    EXPECT_LT(angle(c.direction, axis), 0.19 * M_PI / 180.0 / 200.0);
  }
  EXPECT_GT(valid, 1500);  // all but the half periods at both ends
  EXPECT_FALSE(centres.front().valid);
  EXPECT_FALSE(centres.back().valid);
  // Without averaging the boresight itself is the radius away.
  EXPECT_NEAR(angle(b[1000], axis), 0.19 * M_PI / 180.0, 1e-9);
}

TEST(ScanCentre, AGapInsideTheWindowGivesNoCentre) {
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  std::vector<std::int64_t> t;
  std::vector<Eigen::Vector3d> b;
  circle(axis, 0.01, 1'000 * kMs, 10 * kMs, 10'000 * kMs, t, b);
  // Drop a quarter turn around 5 s.
  std::vector<std::int64_t> t2;
  std::vector<Eigen::Vector3d> b2;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] > 5'000 * kMs && t[i] < 5'250 * kMs) continue;
    t2.push_back(t[i]);
    b2.push_back(b[i]);
  }
  const auto centres = scan_centres(t2, b2, 1'000 * kMs, 50 * kMs);
  for (std::size_t i = 0; i < t2.size(); ++i) {
    // Windows missing more than max_gap of the gap (5.0 to 5.25 s): centres 4.55 to 5.7 s.
    const bool near_gap = t2[i] > 4'550 * kMs && t2[i] < 5'700 * kMs;
    if (near_gap) {
      EXPECT_FALSE(centres[i].valid) << t2[i];
    }
    if (t2[i] > 1'000 * kMs && t2[i] < 4'000 * kMs) {
      EXPECT_TRUE(centres[i].valid) << t2[i];
    }
  }
}

TEST(ScanCentre, RefusesMismatchedInput) {
  const std::vector<std::int64_t> t{0, 1};
  const std::vector<Eigen::Vector3d> b{Eigen::Vector3d::UnitZ()};
  EXPECT_THROW((void)scan_centres(t, b, 10, 10), std::invalid_argument);
  EXPECT_THROW((void)scan_centres(t, std::vector<Eigen::Vector3d>(2), 0, 10),
               std::invalid_argument);
}

}  // namespace
}  // namespace zenith::bench
