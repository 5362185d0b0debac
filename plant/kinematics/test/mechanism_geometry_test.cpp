// Tests of the plant's geometry model: nominal reproduces the patent's formulas, errors land where
// the header says, and the joint-angle frames stay well defined with tilted axes.
#include "plant/kinematics/mechanism_geometry.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>
#include <stdexcept>

#include "plant/kinematics/nominal_geometry.hpp"
#include "plant/kinematics/test/kinematics_test_util.hpp"

namespace zenith::plant {
namespace {

using test::e_of;
using test::kDeg;
const Eigen::Vector3d kZ = Eigen::Vector3d::UnitZ();

TEST(PlantMechanismGeometry, NominalReproducesPatentFormulas) {
  const double r = nominal::kHingeRadius_m;
  const double l = nominal::kLinkLength_m;
  const MechanismGeometry g = MechanismGeometry::nominal(r, l);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> angle(-80 * kDeg, 80 * kDeg);
  for (int i = 0; i < kNumLegs; ++i) {
    EXPECT_LT((g.lower_zero_dir(i) + e_of(i)).norm(), 1e-15);
    EXPECT_LT((g.lower_positive_dir(i) - kZ).norm(), 1e-15);
    EXPECT_LT((g.upper_zero_dir(i) + e_of(i)).norm(), 1e-15);
    EXPECT_LT((g.upper_positive_dir(i) + kZ).norm(), 1e-15);
    EXPECT_LT((g.leg(i).lower_axis - kZ.cross(e_of(i))).norm(), 1e-15);
    for (int k = 0; k < 100; ++k) {
      const double a = angle(rng);
      const Eigen::Vector3d lower = r * e_of(i) + l * (-std::cos(a) * e_of(i) + std::sin(a) * kZ);
      const Eigen::Vector3d upper = r * e_of(i) + l * (-std::cos(a) * e_of(i) - std::sin(a) * kZ);
      EXPECT_LT((g.lower_middle_joint_m(i, a) - lower).norm(), 1e-15 * (r + l));
      EXPECT_LT((g.upper_middle_joint_m(i, a) - upper).norm(), 1e-15 * (r + l));
      EXPECT_NEAR(g.lower_joint_angle_rad(i, lower), a, 1e-14);
      EXPECT_NEAR(g.upper_joint_angle_rad(i, upper), a, 1e-14);
    }
  }
  EXPECT_LT((g.boresight_upper() - kZ).norm(), 1e-16);
}

GeometryErrors random_errors(std::mt19937_64& rng, double sigma_m, double sigma_rad) {
  std::normal_distribution<double> n(0.0, 1.0);
  GeometryErrors e;
  for (auto& leg : e.legs) {
    leg.lower_hinge_offset_m = sigma_m * Eigen::Vector3d(n(rng), n(rng), n(rng));
    leg.upper_hinge_offset_m = sigma_m * Eigen::Vector3d(n(rng), n(rng), n(rng));
    leg.lower_axis_tilt_rad = sigma_rad * Eigen::Vector2d(n(rng), n(rng));
    leg.upper_axis_tilt_rad = sigma_rad * Eigen::Vector2d(n(rng), n(rng));
    leg.lower_link_error_m = sigma_m * n(rng);
    leg.upper_link_error_m = sigma_m * n(rng);
  }
  e.lower_hinge_radius_error_m = sigma_m * n(rng);
  e.upper_hinge_radius_error_m = sigma_m * n(rng);
  e.boresight_offset_rad = sigma_rad * Eigen::Vector2d(n(rng), n(rng));
  return e;
}

TEST(PlantMechanismGeometry, ErrorsLandWhereDocumented) {
  std::mt19937_64 rng(2);
  const GeometryErrors e = random_errors(rng, 1e-3, 0.05);
  const double r = 0.1;
  const double l = 0.08;
  const MechanismGeometry g = MechanismGeometry::with_errors(e, r, l);
  for (int i = 0; i < kNumLegs; ++i) {
    const LegErrors& le = e.legs[static_cast<std::size_t>(i)];
    const LegGeometry& leg = g.leg(i);
    EXPECT_LT((leg.lower_hinge_m -
               ((r + e.lower_hinge_radius_error_m) * e_of(i) + le.lower_hinge_offset_m))
                  .norm(),
              1e-16);
    EXPECT_LT((leg.upper_hinge_m -
               ((r + e.upper_hinge_radius_error_m) * e_of(i) + le.upper_hinge_offset_m))
                  .norm(),
              1e-16);
    EXPECT_DOUBLE_EQ(leg.lower_link_m, l + le.lower_link_error_m);
    EXPECT_DOUBLE_EQ(leg.upper_link_m, l + le.upper_link_error_m);
    const Eigen::Vector3d t = kZ.cross(e_of(i));
    const Eigen::Vector3d lower_axis = Eigen::AngleAxisd(le.lower_axis_tilt_rad[0], e_of(i)) *
                                       (Eigen::AngleAxisd(le.lower_axis_tilt_rad[1], kZ) * t);
    EXPECT_LT((leg.lower_axis - lower_axis).norm(), 1e-15);
    // Joint frames: orthonormal, normal to the axis, w = a x u (lower), W = U x T (upper).
    EXPECT_NEAR(g.lower_zero_dir(i).norm(), 1.0, 1e-15);
    EXPECT_NEAR(g.lower_zero_dir(i).dot(leg.lower_axis), 0.0, 1e-15);
    EXPECT_LT((g.lower_positive_dir(i) - leg.lower_axis.cross(g.lower_zero_dir(i))).norm(), 1e-15);
    EXPECT_NEAR(g.upper_zero_dir(i).dot(leg.upper_axis), 0.0, 1e-15);
    EXPECT_LT((g.upper_positive_dir(i) - g.upper_zero_dir(i).cross(leg.upper_axis)).norm(), 1e-15);
    // Zero directions stay close to the inward radial.
    EXPECT_GT(g.lower_zero_dir(i).dot(-e_of(i)), 0.99);
    EXPECT_GT(g.upper_zero_dir(i).dot(-e_of(i)), 0.99);
    // Joint angles round-trip through the middle joint with tilted axes.
    for (double a : {-1.0, -0.2, 0.0, 0.3, 1.2, 2.5}) {
      EXPECT_NEAR(g.lower_joint_angle_rad(i, g.lower_middle_joint_m(i, a)), a, 1e-13);
      EXPECT_NEAR(g.upper_joint_angle_rad(i, g.upper_middle_joint_m(i, a)), a, 1e-13);
      EXPECT_NEAR((g.lower_middle_joint_m(i, a) - leg.lower_hinge_m).norm(), leg.lower_link_m,
                  1e-16);
    }
  }
}

TEST(PlantMechanismGeometry, TiltSignConventions) {
  GeometryErrors e;
  e.legs[0].lower_axis_tilt_rad = {0.01, 0.0};  // about e_1 = x: +tangent end (+y) up
  e.legs[1].lower_axis_tilt_rad = {0.0, 0.01};  // about z: +tangent end towards -e_2
  e.legs[2].upper_axis_tilt_rad = {0.01, 0.0};
  const MechanismGeometry g = MechanismGeometry::with_errors(e);
  EXPECT_NEAR(g.leg(0).lower_axis.z(), std::sin(0.01), 1e-15);
  EXPECT_NEAR(g.leg(1).lower_axis.dot(e_of(1)), -std::sin(0.01), 1e-15);
  EXPECT_NEAR(g.leg(2).upper_axis.z(), std::sin(0.01), 1e-15);
}

TEST(PlantMechanismGeometry, BoresightOffsetAboutXThenY) {
  GeometryErrors e;
  const double ox = 0.003;
  const double oy = -0.002;
  e.boresight_offset_rad = {ox, oy};
  const MechanismGeometry g = MechanismGeometry::with_errors(e);
  const Eigen::Vector3d expected(std::sin(oy), -std::sin(ox) * std::cos(oy),
                                 std::cos(ox) * std::cos(oy));
  EXPECT_LT((g.boresight_upper() - expected).norm(), 1e-16);
}

TEST(PlantMechanismGeometry, JointRateMatchesFiniteDifference) {
  std::mt19937_64 rng(3);
  const MechanismGeometry g = MechanismGeometry::with_errors(random_errors(rng, 1e-3, 0.05));
  const double h = 1e-6;
  for (int i = 0; i < kNumLegs; ++i) {
    for (double a : {-0.5, 0.1, 0.9}) {
      const Eigen::Vector3d fd =
          (g.lower_middle_joint_m(i, a + h) - g.lower_middle_joint_m(i, a - h)) / (2 * h);
      EXPECT_LT((g.lower_middle_joint_rate_m(i, a) - fd).norm(), 1e-9 * g.nominal_link_length_m());
    }
  }
}

// The middle joints' link-end offsets: along, across and axial in the lower link's own frame,
// turning with it; the rate stays the derivative; the two frame conversions are inverses.
TEST(PlantMechanismGeometry, LinkEndOffsetsSitInTheLowerLinksFrame) {
  std::mt19937_64 rng(8);
  MechanismGeometry g = MechanismGeometry::with_errors(random_errors(rng, 1e-4, 0.02));
  const MechanismGeometry rigid = g;
  const LinkEndOffsets o = {Eigen::Vector3d(1e-4, 0, 0), Eigen::Vector3d(0, 2e-4, 0),
                            Eigen::Vector3d(-1e-4, 3e-5, 5e-5)};
  g.set_link_end_offsets(o);
  EXPECT_EQ(g.link_end_offsets(), o);
  const double h = 1e-6;
  for (int i = 0; i < kNumLegs; ++i) {
    const auto k = static_cast<std::size_t>(i);
    for (double a : {-0.4, 0.3, 1.1}) {
      const Eigen::Vector3d along =
          (rigid.lower_middle_joint_m(i, a) - g.leg(i).lower_hinge_m) / g.leg(i).lower_link_m;
      const Eigen::Vector3d across = g.leg(i).lower_axis.cross(along);
      const Eigen::Vector3d expected = rigid.lower_middle_joint_m(i, a) + o[k].x() * along +
                                       o[k].y() * across + o[k].z() * g.leg(i).lower_axis;
      EXPECT_LT((g.lower_middle_joint_m(i, a) - expected).norm(), 1e-16);
      const Eigen::Vector3d fd =
          (g.lower_middle_joint_m(i, a + h) - g.lower_middle_joint_m(i, a - h)) / (2 * h);
      EXPECT_LT((g.lower_middle_joint_rate_m(i, a) - fd).norm(), 1e-9 * g.nominal_link_length_m());
      const Eigen::Vector3d v(0.3, -0.2, 0.7);
      EXPECT_LT((g.base_to_lower_link_frame(i, a, g.lower_link_frame_to_base(i, a, v)) - v).norm(),
                1e-15);
      EXPECT_LT((g.lower_link_frame_to_base(i, a, {1, 0, 0}) - along).norm(), 1e-15);
      // The rigid link's angle is still the angle of its own end.
      EXPECT_NEAR(g.lower_joint_angle_rad(i, rigid.lower_middle_joint_m(i, a)), a, 1e-13);
    }
  }
}

TEST(PlantMechanismGeometry, RejectsInvalidGeometry) {
  GeometryErrors shorter;
  shorter.legs[1].upper_link_error_m = -nominal::kLinkLength_m;  // zero length
  EXPECT_THROW((void)MechanismGeometry::with_errors(shorter), std::invalid_argument);
  GeometryErrors radius;
  radius.lower_hinge_radius_error_m = -0.2;
  EXPECT_THROW((void)MechanismGeometry::with_errors(radius), std::invalid_argument);
  GeometryErrors radial_axis;
  radial_axis.legs[0].lower_axis_tilt_rad = {0.0, std::numbers::pi / 2};  // axis along -e_1
  EXPECT_THROW((void)MechanismGeometry::with_errors(radial_axis), std::invalid_argument);
  GeometryErrors nan;
  nan.legs[2].lower_hinge_offset_m.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)MechanismGeometry::with_errors(nan), std::invalid_argument);
  EXPECT_THROW((void)MechanismGeometry::nominal(-0.1, 0.08), std::invalid_argument);
  EXPECT_NO_THROW((void)MechanismGeometry::with_errors(GeometryErrors{}));
}

}  // namespace
}  // namespace zenith::plant
