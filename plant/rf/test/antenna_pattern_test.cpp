// The pattern against its closed forms: the uniform and the parabolic aperture's half power,
// null and first sidelobe (Bessel zeros), the default taper's figures in docs/plant-rf.md, the
// table against the Bessel functions, a monotonic main lobe, real nulls.
#include "plant/rf/antenna_pattern.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace zenith::plant::rf {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
// First zeros of J1, J2, J3 (Abramowitz & Stegun, table 9.5).
constexpr double kJ11 = 3.8317059702;
constexpr double kJ21 = 5.1356223018;
constexpr double kJ31 = 6.3801618959;

AntennaPattern pattern_with_taper(double edge_taper_db) {
  AntennaParams p;
  p.edge_taper_db = edge_taper_db;
  return AntennaPattern(p);
}

// u of an angle for the pattern.
double u_of(const AntennaPattern& a, double theta_rad) {
  return a.u_per_sin() * std::sin(theta_rad);
}

TEST(AntennaPattern, UniformApertureIsTheAiryPattern) {
  const AntennaPattern a = pattern_with_taper(0.0);
  EXPECT_EQ(a.pedestal(), 1.0);
  // 2 J1(u)/u: half power at u = 1.61634, null at j11, sidelobe peak at j21 (where J2 = 0).
  EXPECT_NEAR(u_of(a, a.half_power_beamwidth_rad() / 2), 1.616340, 1e-6);
  EXPECT_NEAR(u_of(a, a.first_null_rad()), kJ11, 1e-8);
  EXPECT_NEAR(u_of(a, a.first_sidelobe_rad()), kJ21, 1e-8);
  EXPECT_NEAR(a.first_sidelobe_db(),
              20 * std::log10(2 * std::abs(std::cyl_bessel_j(1.0, kJ21)) / kJ21), 1e-9);
  EXPECT_NEAR(a.first_sidelobe_db(), -17.570, 1e-3);
}

TEST(AntennaPattern, ParabolicTaperIsTheSecondLambdaFunction) {
  const AntennaPattern a = pattern_with_taper(300.0);  // pedestal 1e-15
  // 8 J2(u)/u²: null at j21, sidelobe peak at j31 (where J3 = 0), −24.64 dB, HPBW 72.75 λ/D.
  EXPECT_NEAR(u_of(a, a.first_null_rad()), kJ21, 1e-7);
  EXPECT_NEAR(u_of(a, a.first_sidelobe_rad()), kJ31, 1e-7);
  EXPECT_NEAR(a.first_sidelobe_db(),
              20 * std::log10(8 * std::abs(std::cyl_bessel_j(2.0, kJ31)) / (kJ31 * kJ31)), 1e-9);
  EXPECT_NEAR(a.first_sidelobe_db(), -24.639, 1e-3);
  EXPECT_NEAR(u_of(a, a.half_power_beamwidth_rad() / 2), 1.994417, 1e-5);
}

TEST(AntennaPattern, DefaultTaperFiguresAsDocumented) {
  const AntennaPattern a{AntennaParams{}};  // 1.2 m, 12 GHz, 12 dB edge taper
  const double lambda_over_d = a.wavelength_m() / 1.2;
  // docs/plant-rf.md: HPBW 66.26 λ/D (1.379° here; the 70 λ/D rule gives 1.457°), first null
  // at u = 4.5764, first sidelobe −22.92 dB at u = 5.7647.
  EXPECT_NEAR(a.half_power_beamwidth_rad() / kDeg / lambda_over_d, 66.26, 0.01);
  EXPECT_NEAR(a.half_power_beamwidth_rad() / kDeg, 1.379, 0.001);
  EXPECT_NEAR(70.0 * lambda_over_d, 1.457, 0.001);
  EXPECT_NEAR(u_of(a, a.first_null_rad()), 4.5764, 1e-4);
  EXPECT_NEAR(u_of(a, a.first_sidelobe_rad()), 5.7647, 1e-4);
  EXPECT_NEAR(a.first_sidelobe_db(), -22.92, 0.01);
  EXPECT_NEAR(a.peak_gain_dbi(),
              10 * std::log10(0.65 * std::pow(std::numbers::pi * 1.2 / a.wavelength_m(), 2)),
              1e-12);
  // The half-power point and the sidelobe through gain_db (the table).
  EXPECT_NEAR(a.gain_db(a.half_power_beamwidth_rad() / 2), -10 * std::log10(2.0), 1e-7);
  EXPECT_NEAR(a.gain_db(a.first_sidelobe_rad()), a.first_sidelobe_db(), 1e-7);
  EXPECT_LT(a.gain_db(a.first_sidelobe_rad() * 0.98), a.first_sidelobe_db());
  EXPECT_LT(a.gain_db(a.first_sidelobe_rad() * 1.02), a.first_sidelobe_db());
}

TEST(AntennaPattern, TableFollowsTheBesselFunctions) {
  const AntennaPattern a{AntennaParams{}};
  double worst = 0.0;
  for (double u = 0.0; u < 45.0; u += 0.0037) {
    worst = std::max(worst, std::abs(a.field(u) - pattern_field(u, a.pedestal())));
  }
  EXPECT_LT(worst, 1e-8);
  // The slope is the derivative of the field.
  for (double u : {0.3, 2.0, 4.4, 7.7, 20.1}) {
    const double h = 1e-6;
    const double numeric = (pattern_field(u + h, 0.3) - pattern_field(u - h, 0.3)) / (2 * h);
    EXPECT_NEAR(pattern_field_slope(u, 0.3), numeric, 1e-8) << u;
  }
}

TEST(AntennaPattern, MainLobeFallsMonotonicallyToARealNull) {
  const AntennaPattern a{AntennaParams{}};
  EXPECT_EQ(a.gain_db(0.0), 0.0);
  double previous = 0.0;
  const double null = a.first_null_rad();
  for (int k = 1; k < 2000; ++k) {
    const double g = a.gain_db(null * k / 2000.0);
    ASSERT_LT(g, previous) << k;
    previous = g;
  }
  // The field changes sign across the null: a real zero, not a dip.
  EXPECT_GT(a.field(u_of(a, null * 0.999)), 0.0);
  EXPECT_LT(a.field(u_of(a, null * 1.001)), 0.0);
  EXPECT_LT(a.gain_db(null), -60.0);
  // Symmetric, and nothing behind the reflector.
  EXPECT_EQ(a.gain_db(-0.01), a.gain_db(0.01));
  EXPECT_EQ(a.gain_db(std::numbers::pi / 2), AntennaPattern::kFloorDb);
  EXPECT_EQ(a.gain_db(3.0), AntennaPattern::kFloorDb);
  // Far out (beyond the table) the sidelobes are low but finite.
  const double far = a.gain_db(30.0 * kDeg);
  EXPECT_LT(far, -40.0);
  EXPECT_GE(far, AntennaPattern::kFloorDb);
}

TEST(AntennaPattern, RefusesNonsense) {
  AntennaParams p;
  p.diameter_m = 0.0;
  EXPECT_THROW(AntennaPattern{p}, std::invalid_argument);
  p = {};
  p.edge_taper_db = -1.0;
  EXPECT_THROW(AntennaPattern{p}, std::invalid_argument);
}

}  // namespace
}  // namespace zenith::plant::rf
