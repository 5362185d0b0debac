#include "controller/control/site_tangent.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace zenith::ctl {
namespace {

constexpr double kSmallRad = 1e-4;  // about 0.006°: a tracking offset's size

Vec2 site_offset(const MountAlignment& a, const Vec3& r, const Vec2& o) {
  return site_axes_from_mount_tangent(a, r) * o;
}

// On a level base the site's azimuth runs against the mount's (site az = heading − mount az):
// the site components are the mount's own local az/el components, the azimuth one negated,
// whatever the heading.
TEST(SiteTangent, PureHeadingIsTheMountsOwnAzElAxes) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> az(0.0, kTwoPi), el(deg_to_rad(5.0), deg_to_rad(88.0)),
      off(-0.01, 0.01);
  for (int i = 0; i < 500; ++i) {
    const MountAlignment a{az(rng)};
    const Pointing mount{az(rng), el(rng)};
    const Vec3 r = boresight_from_pointing(mount);
    const Vec2 o(off(rng), off(rng));
    const Vec3 t = tangent_basis(r) * o;
    const double sa = std::sin(mount.az_rad), ca = std::cos(mount.az_rad);
    const double se = std::sin(mount.el_rad), ce = std::cos(mount.el_rad);
    const Vec3 mount_az_axis(-sa, ca, 0.0), mount_el_axis(-se * ca, -se * sa, ce);
    const Vec2 got = site_offset(a, r, o);
    EXPECT_NEAR(got[0], -t.dot(mount_az_axis), 1e-15);
    EXPECT_NEAR(got[1], t.dot(mount_el_axis), 1e-15);
  }
}

// The offset that reaches the site direction raised by δ in elevation is (0, δ); the one that
// moves along the azimuth by δ on the sky (Δaz = δ / cos el) is (δ, 0) to first order: with a
// heading and a levelling tilt, on either side of the mount's zenith.
TEST(SiteTangent, ElevationAndAzimuthOffsetsOnTheSky) {
  const MountAlignment a{deg_to_rad(123.0), deg_to_rad(0.4), deg_to_rad(-0.7)};
  for (const SitePointing s : {SitePointing{deg_to_rad(10.0), deg_to_rad(30.0)},
                               SitePointing{deg_to_rad(200.0), deg_to_rad(75.0)},
                               SitePointing{deg_to_rad(300.0), deg_to_rad(89.5)}}) {
    const Vec3 r = mount_boresight_from_site(a, s);
    const Vec3 up = mount_boresight_from_site(a, {s.az_rad, s.el_rad + kSmallRad});
    const Vec2 el = site_offset(a, r, pointing_error_rad(r, up));
    EXPECT_NEAR(el[0], 0.0, 1e-12) << "el " << s.el_rad;
    EXPECT_NEAR(el[1], kSmallRad, 1e-12);
    const double d_az = kSmallRad / std::cos(s.el_rad);
    const Vec3 along = mount_boresight_from_site(a, {s.az_rad + d_az, s.el_rad});
    const Vec2 xel = site_offset(a, r, pointing_error_rad(r, along));
    // A constant-elevation path bows towards the zenith by cos el sin el (1 − cos Δaz).
    const double second_order = kSmallRad * d_az * d_az;
    EXPECT_NEAR(xel[0], kSmallRad, second_order) << "el " << s.el_rad;
    EXPECT_NEAR(xel[1], 0.5 * kSmallRad * d_az * std::sin(s.el_rad), second_order);
  }
}

// Lengths kept; the handedness flips (site azimuth clockwise, the tangent basis counter-clockwise).
TEST(SiteTangent, IsAnOrthogonalMapThatFlipsTheHandedness) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> az(0.0, kTwoPi), el(deg_to_rad(1.0), deg_to_rad(90.0)),
      tilt(-0.02, 0.02);
  for (int i = 0; i < 500; ++i) {
    const MountAlignment a{az(rng), tilt(rng), tilt(rng)};
    const Eigen::Matrix2d m =
        site_axes_from_mount_tangent(a, boresight_from_pointing({az(rng), el(rng)}));
    EXPECT_NEAR((m.transpose() * m - Eigen::Matrix2d::Identity()).norm(), 0.0, 1e-14);
    EXPECT_NEAR(m.determinant(), -1.0, 1e-14);
  }
}

}  // namespace
}  // namespace zenith::ctl
