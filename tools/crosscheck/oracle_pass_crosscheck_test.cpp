// The bench's pass model (bench/oracle/, written from docs/test-cases.md) against the controller's
// (controller/control/overhead_pass.hpp), two implementations written apart: on random passes
// they must agree to rounding, and the bench's culmination on the right (the mirrored model
// flown backwards) must be the controller's model run that way.
//
// Bound: both evaluate the same geometry in doubles, positions of ~10⁷ m whose difference from
// the site is at least the altitude (3·10⁵ m), so each direction carries a relative rounding of
// ~10⁻¹⁶ · 10⁷ / 3·10⁵ ≈ 3·10⁻¹⁵ rad, and the controller's az/el output about as much again;
// times are the same whole nanoseconds on both sides. 1e-9° (1.7·10⁻¹¹ rad) leaves three orders
// of magnitude for differences in the order of operations, and is still a million times below
// anything a criterion bounds: a wrong constant, sign or side shows by degrees.
//
// This test found a fault of the controller's model: it searched the ground track's offset (the
// central angle λ₀ at culmination) only in [0, 0.5] rad, so a low culmination from a high orbit
// (below 8.1° from 1500 km, 13.7° from 2000 km) culminated at the elevation of λ₀ = 0.5 rad.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>

#include "bench/cases/case_loader.hpp"
#include "bench/cases/test/case_files.hpp"
#include "bench/oracle/case_time.hpp"
#include "bench/oracle/pass_model.hpp"
#include "bench/oracle/site_direction.hpp"
#include "bench/oracle/target_oracle.hpp"
#include "controller/control/overhead_pass.hpp"

namespace zenith::bench {
namespace {

constexpr double kBoundDeg = 1e-9;
constexpr double kRadPerDeg = std::numbers::pi / 180.0;

Eigen::Vector3d controller_direction(const ctl::OverheadPass& pass, std::int64_t t_ns) {
  const ctl::SitePointing p = ctl::pass_direction(pass, t_ns);
  return site_unit(ctl::rad_to_deg(p.az_rad), ctl::rad_to_deg(p.el_rad));
}

ctl::OverheadPass controller_pass(const PassGeometry& geometry, std::int64_t culmination_ns) {
  ctl::OverheadPass pass;
  pass.altitude_m = geometry.altitude_m;
  pass.max_elevation_rad = ctl::deg_to_rad(geometry.max_elevation_deg);
  pass.heading_rad = ctl::deg_to_rad(geometry.heading_deg);
  pass.culmination_ns = culmination_ns;
  return pass;
}

TEST(OraclePassCrosscheck, RandomPassesAgreeWithTheController) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> altitude_km(300.0, 2000.0), max_el_deg(5.0, 90.0),
      heading_deg(0.0, 360.0);
  std::uniform_int_distribution<std::int64_t> offset_ns(-300'000'000'000, 300'000'000'000),
      culmination_ns(0, 100'000'000'000);
  constexpr int kPasses = 300;
  constexpr int kInstantsPerPass = 60;
  int high_and_low = 0;  // offsets beyond 0.5 rad, where the controller's model once failed
  double worst_deg = 0.0;
  for (int i = 0; i < kPasses; ++i) {
    // A few exactly through zenith, where the azimuth swings.
    const double max_el = i % 25 == 0 ? 90.0 : max_el_deg(rng);
    const PassGeometry geometry{altitude_km(rng) * 1e3, max_el, heading_deg(rng)};
    const PassModel bench(geometry);
    if (bench.culmination_central_angle_rad() > 0.5) ++high_and_low;
    const ctl::OverheadPass controller = controller_pass(geometry, culmination_ns(rng));
    for (int k = 0; k < kInstantsPerPass; ++k) {
      const std::int64_t from_culmination_ns = k == 0 ? 0 : offset_ns(rng);
      const double error_deg = angle_between_deg(
          bench.direction_at(to_s(from_culmination_ns)),
          controller_direction(controller, controller.culmination_ns + from_culmination_ns));
      worst_deg = std::max(worst_deg, error_deg);
      ASSERT_LT(error_deg, kBoundDeg)
          << "altitude " << geometry.altitude_m << " m, max el " << max_el << ", heading "
          << geometry.heading_deg << ", at " << to_s(from_culmination_ns) << " s";
    }
  }
  EXPECT_GE(high_and_low, 3);  // the random passes reach the part of the sky that once failed
  std::printf(
      "%d passes (%d with a ground-track offset beyond 0.5 rad) x %d instants: largest "
      "difference %.3e deg (bound %.0e)\n",
      kPasses, high_and_low, kInstantsPerPass, worst_deg, kBoundDeg);
}

TEST(OraclePassCrosscheck, ALowPassFromAHighOrbitCulminatesAtItsOwnElevation) {
  // 2000 km, 5°: λ₀ = 0.66 rad, beyond the 0.5 rad the controller's model once searched (it
  // culminated at 13.66°).
  const PassGeometry geometry{2000e3, 5.0, 0.0};
  EXPECT_GT(PassModel(geometry).culmination_central_angle_rad(), 0.5);
  const ctl::OverheadPass controller = controller_pass(geometry, 0);
  EXPECT_NEAR(site_deg(PassModel(geometry).direction_at(0.0)).el_deg, 5.0, 1e-9);
  EXPECT_NEAR(ctl::rad_to_deg(ctl::pass_direction(controller, 0).el_rad), 5.0, 1e-9);
}

TEST(OraclePassCrosscheck, ACulminationOnTheRightIsTheControllersModelFlownBackwards) {
  for (const std::string side : {"left", "right"}) {
    SCOPED_TRACE(side);
    // Heading 75: the left culmination at 345, the right one at 165.
    const TestCase tc = load_case(test::write_file(
        test::test_dir() / "right.yaml",
        "name: t\ndescription: x\nduration_s: 600\nstart_s: 2\n"
        "trajectory: {kind: pass, altitude_km: 700, max_elevation_deg: 55, heading_deg: 75, "
        "culmination_az_deg: " +
            std::string(side == "left" ? "345" : "165") + ", culmination_s: 300}\n"));
    const auto& pass = std::get<PassTrajectory>(tc.trajectory);
    ASSERT_EQ(pass.time_reversed, side == "right");
    const TargetOracle oracle(tc);
    const ctl::OverheadPass controller =
        controller_pass({700e3, 55.0, pass.model_heading_deg}, to_ns(2.0 + 300.0));
    for (std::int64_t t_ns = to_ns(2.0); t_ns <= to_ns(600.0); t_ns += 250'000'000) {
      const std::int64_t from_culmination_ns = t_ns - controller.culmination_ns;
      const std::int64_t controller_ns =
          controller.culmination_ns +
          (pass.time_reversed ? -from_culmination_ns : from_culmination_ns);
      const auto target = oracle.target_at(t_ns);
      ASSERT_TRUE(target);
      ASSERT_LT(angle_between_deg(*target, controller_direction(controller, controller_ns)),
                kBoundDeg)
          << to_s(t_ns);
    }
  }
}

}  // namespace
}  // namespace zenith::bench
