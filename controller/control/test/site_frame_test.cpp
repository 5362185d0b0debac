#include "controller/control/site_frame.hpp"

#include <gtest/gtest.h>

#include <random>

namespace zenith::ctl {
namespace {

double site_az_deg(const MountAlignment& a, const Pointing& mount) {
  return rad_to_deg(site_pointing_from_mount(a, boresight_from_pointing(mount)).az_rad);
}

TEST(SiteFrame, SitePointingConventions) {
  // ENU: north is +y, east is +x; azimuth clockwise from north.
  EXPECT_NEAR((site_vector_from_pointing({0.0, 0.0}) - Vec3::UnitY()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((site_vector_from_pointing({0.5 * kPi, 0.0}) - Vec3::UnitX()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((site_vector_from_pointing({1.2, 0.5 * kPi}) - Vec3::UnitZ()).norm(), 0.0, 1e-15);
  EXPECT_EQ(site_pointing_from_vector(Vec3::UnitZ()).az_rad, 0.0);
  EXPECT_NEAR(rad_to_deg(site_pointing_from_vector(-Vec3::UnitX()).az_rad), 270.0, 1e-12);
}

// The handedness: mount azimuth runs counter-clockwise from x, site azimuth clockwise from north,
// so site az = heading − mount az.
TEST(SiteFrame, KnownValuesOnALevelBase) {
  struct Case {
    double heading_deg, mount_az_deg, site_az_deg;
  };
  const Case cases[] = {
      {0.0, 0.0, 0.0},       // x towards north
      {0.0, 90.0, 270.0},    // mount +y is west when x is north
      {90.0, 0.0, 90.0},     // x towards east
      {90.0, 90.0, 0.0},     // then +y is north
      {30.0, 10.0, 20.0},    //
      {30.0, 200.0, 190.0},  // wraps: 30 − 200 = −170 → 190
  };
  for (const Case& c : cases) {
    const MountAlignment a{deg_to_rad(c.heading_deg)};
    const Pointing mount{deg_to_rad(c.mount_az_deg), deg_to_rad(40.0)};
    EXPECT_NEAR(site_az_deg(a, mount), c.site_az_deg, 1e-9)
        << "heading " << c.heading_deg << " mount az " << c.mount_az_deg;
    EXPECT_NEAR(rad_to_deg(site_pointing_from_mount(a, boresight_from_pointing(mount)).el_rad),
                40.0, 1e-9);
  }
}

TEST(SiteFrame, TiltLeansTheMountZenith) {
  // tilt_about_y > 0 leans the mount's z towards its +x: the mount zenith is at site el 89°,
  // in the direction of the mount's x (site az = heading).
  const MountAlignment about_y{deg_to_rad(30.0), 0.0, deg_to_rad(1.0)};
  const SitePointing zy = site_pointing_from_mount(about_y, Vec3::UnitZ());
  EXPECT_NEAR(rad_to_deg(zy.el_rad), 89.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(zy.az_rad), 30.0, 1e-9);
  // tilt_about_x > 0 leans it towards the mount's −y: mount az 270°, site az = 30 − 270 = 120°.
  const MountAlignment about_x{deg_to_rad(30.0), deg_to_rad(1.0), 0.0};
  const SitePointing zx = site_pointing_from_mount(about_x, Vec3::UnitZ());
  EXPECT_NEAR(rad_to_deg(zx.el_rad), 89.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(zx.az_rad), 120.0, 1e-9);
  // The site zenith then sits 1° off the mount zenith, on the other side.
  const Pointing mount =
      pointing_from_boresight(mount_boresight_from_site(about_y, {0.0, kPi / 2}));
  EXPECT_NEAR(rad_to_deg(mount.el_rad), 89.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(mount.az_rad), 180.0, 1e-9);
}

TEST(SiteFrame, RoundTripAndRotationIsProper) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> az(-kTwoPi, 2.0 * kTwoPi), el(-0.5 * kPi, 0.5 * kPi),
      tilt(-0.02, 0.02);
  for (int i = 0; i < 2000; ++i) {
    const MountAlignment a{az(rng), tilt(rng), tilt(rng)};
    const Mat3 r = site_from_mount_rotation(a);
    EXPECT_NEAR((r.transpose() * r - Mat3::Identity()).norm(), 0.0, 1e-14);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
    const SitePointing site{az(rng), el(rng)};
    const Vec3 b = mount_boresight_from_site(a, site);
    EXPECT_NEAR(b.norm(), 1.0, 1e-14);
    const Vec3 back = site_vector_from_pointing(site_pointing_from_mount(a, b));
    EXPECT_NEAR((back - site_vector_from_pointing(site)).norm(), 0.0, 1e-13);
  }
}

// Vectors, not angles: directions a hair from the zenith on either side stay a hair apart.
TEST(SiteFrame, NoSingularityAtZenith) {
  const MountAlignment a{deg_to_rad(123.0), deg_to_rad(0.01), deg_to_rad(-0.02)};
  const Vec3 b1 = mount_boresight_from_site(a, {deg_to_rad(10.0), deg_to_rad(89.9999)});
  const Vec3 b2 = mount_boresight_from_site(a, {deg_to_rad(190.0), deg_to_rad(89.9999)});
  EXPECT_NEAR(rad_to_deg(great_circle_rad(b1, b2)), 0.0002, 1e-9);
  const SitePointing z = site_pointing_from_mount(a, mount_boresight_from_site(a, {1.0, kPi / 2}));
  EXPECT_NEAR(z.el_rad, kPi / 2, 1e-12);
}

}  // namespace
}  // namespace zenith::ctl
