#include "controller/kinematics/boresight.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace zenith::ctl {
namespace {

Vec3 random_upper_hemisphere(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> az(0.0, kTwoPi), el(deg_to_rad(-30.0), kPi / 2);
  return boresight_from_pointing({az(rng), el(rng)});
}

TEST(Boresight, PointingRoundTripAndConventions) {
  EXPECT_NEAR(boresight_from_pointing({0.0, kPi / 2}).z(), 1.0, 1e-15);
  const Vec3 east = boresight_from_pointing({kPi / 2, 0.0});  // az 90°: towards +y
  EXPECT_NEAR(east.y(), 1.0, 1e-15);
  std::mt19937_64 rng(1);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 b = random_upper_hemisphere(rng);
    const Pointing p = pointing_from_boresight(b);
    EXPECT_GE(p.az_rad, 0.0);
    EXPECT_LT(p.az_rad, kTwoPi);
    EXPECT_NEAR((boresight_from_pointing(p) - b).norm(), 0.0, 1e-14);
  }
  EXPECT_EQ(pointing_from_boresight(Vec3::UnitZ()).az_rad, 0.0);
  EXPECT_EQ(wrap_two_pi(-1e-20), 0.0);
  EXPECT_NEAR(wrap_two_pi(-kPi / 2), 1.5 * kPi, 1e-15);
}

TEST(Boresight, MidPlaneNormalIsHalfway) {
  std::mt19937_64 rng(2);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 b = random_upper_hemisphere(rng);
    const Vec3 n = mid_plane_normal_from_boresight(b);
    // The mirror image of z in the plane ⊥ n, flipped, is the boresight.
    const Vec3 mirrored_z = Vec3::UnitZ() - 2.0 * n.z() * n;
    EXPECT_NEAR((-mirrored_z - b).norm(), 0.0, 1e-14);
    EXPECT_NEAR((boresight_from_mid_plane_normal(n) - b).norm(), 0.0, 1e-14);
    // Its tilt is half the zenith angle.
    EXPECT_NEAR(2.0 * std::acos(n.z()), std::acos(b.z()), 1e-7);
  }
}

TEST(Boresight, TangentBasisIsOrthonormalAndTangent) {
  std::mt19937_64 rng(3);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 b = random_upper_hemisphere(rng);
    const auto t = tangent_basis(b);
    EXPECT_NEAR(t.col(0).norm(), 1.0, 1e-13);
    EXPECT_NEAR(t.col(1).norm(), 1.0, 1e-13);
    EXPECT_NEAR(t.col(0).dot(t.col(1)), 0.0, 1e-13);
    EXPECT_NEAR(t.col(0).dot(b), 0.0, 1e-13);
    // Right-handed: t_x × t_y = b.
    EXPECT_NEAR((t.col(0).cross(t.col(1)) - b).norm(), 0.0, 1e-13);
  }
  const auto at_zenith = tangent_basis(Vec3::UnitZ());
  EXPECT_NEAR((at_zenith.col(0) - Vec3::UnitX()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((at_zenith.col(1) - Vec3::UnitY()).norm(), 0.0, 1e-15);
}

TEST(Boresight, ErrorIsGreatCircleAndInvertsOffset) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> small(-0.05, 0.05);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 commanded = random_upper_hemisphere(rng);
    const Vec2 offset(small(rng), small(rng));
    const Vec3 actual = offset_boresight(commanded, offset);
    EXPECT_NEAR(actual.norm(), 1.0, 1e-14);
    const Vec2 error = pointing_error_rad(commanded, actual);
    EXPECT_NEAR((error - offset).norm(), 0.0, 1e-12);
    EXPECT_NEAR(error.norm(), great_circle_rad(commanded, actual), 1e-12);
  }
  EXPECT_EQ(pointing_error_rad(Vec3::UnitZ(), Vec3::UnitZ()).norm(), 0.0);
}

// The reason for the representation: a constant offset stays constant while the commanded
// direction passes straight over zenith, where az/el differences jump by 180°.
TEST(Boresight, ErrorIsContinuousThroughZenith) {
  const Vec2 offset(0.002, -0.001);
  Vec2 previous = Vec2::Zero();
  for (int k = -100; k <= 100; ++k) {
    // An overhead pass along the x-z plane: elevation rises to 90° and falls on the far side.
    const double tilt_rad = deg_to_rad(0.5 * k);
    const Vec3 commanded(std::sin(tilt_rad), 0.0, std::cos(tilt_rad));
    const Vec2 error = pointing_error_rad(commanded, offset_boresight(commanded, offset));
    EXPECT_NEAR((error - offset).norm(), 0.0, 1e-12) << "tilt " << 0.5 * k << "°";
    if (k > -100) {
      EXPECT_LT((error - previous).norm(), 1e-9);
    }
    previous = error;
  }
}

TEST(Boresight, TangentVelocityMatchesFiniteDifference) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> az(0.0, kTwoPi), el(0.1, 1.5), rate(-0.2, 0.2);
  for (int i = 0; i < 200; ++i) {
    const Pointing p{az(rng), el(rng)};
    const double az_rate = rate(rng), el_rate = rate(rng), dt = 1e-6;
    const Pointing later{p.az_rad + az_rate * dt, p.el_rad + el_rate * dt};
    const Vec2 numeric =
        pointing_error_rad(boresight_from_pointing(p), boresight_from_pointing(later)) / dt;
    EXPECT_NEAR((tangent_velocity_rad_s(p, az_rate, el_rate) - numeric).norm(), 0.0, 1e-6);
  }
  // At zenith an azimuth rate alone does not move the boresight.
  EXPECT_NEAR(tangent_velocity_rad_s({1.0, kPi / 2}, 0.5, 0.0).norm(), 0.0, 1e-15);
}

}  // namespace
}  // namespace zenith::ctl
