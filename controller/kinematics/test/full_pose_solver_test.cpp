#include "controller/kinematics/full_pose_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>

#include <Eigen/Geometry>

#include "controller/kinematics/estimator.hpp"
#include "controller/kinematics/inverse_kinematics.hpp"
#include "tools/testing/allocation_counter.hpp"

namespace zenith::ctl {
namespace {

constexpr MountGeometry kNominal = kDefaultMountGeometry;

Pointing random_pointing(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> az(0.0, kTwoPi), el(deg_to_rad(10.0), kPi / 2);
  return {az(rng), el(rng)};
}

Vec3 random_vector(std::mt19937_64& rng, double size) {
  std::uniform_real_distribution<double> u(-size, size);
  return Vec3(u(rng), u(rng), u(rng));
}

// A mount as built: millimetres off at the hinges and links, half-degree axis tilts, encoder
// zero offsets and a reflector offset, all of the typical profile's order.
FullGeometryParams built_mount(std::mt19937_64& rng) {
  FullGeometryParams p = nominal_full_geometry(kNominal);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (FullLeg& leg : p.legs) {
    leg.lower_hinge_m += random_vector(rng, 1e-3);
    leg.upper_hinge_m += random_vector(rng, 1e-3);
    leg.lower_axis += random_vector(rng, deg_to_rad(0.5));
    leg.upper_axis += random_vector(rng, deg_to_rad(0.5));
    leg.lower_link_m += 5e-4 * u(rng);
    leg.upper_link_m += 5e-4 * u(rng);
    leg.beta_zero_offset_rad = deg_to_rad(0.05) * u(rng);
  }
  p.boresight_offset_rad = Vec2(deg_to_rad(0.05) * u(rng), deg_to_rad(0.05) * u(rng));
  return p;
}

// The pose the mount takes at α, solved from the drives' side starting at the nominal pose of α.
std::optional<PlatformPose> true_pose(const FullGeometry& g, const JointAngles& alpha) {
  PlatformPose nominal_pose;
  PoseSolution truth;
  if (patent_pose(kNominal, FullGeometry(nominal_full_geometry(kNominal)), alpha, nominal_pose) !=
          KinStatus::kOk ||
      pose_from_alpha(g, alpha, nominal_pose, {}, truth) != KinStatus::kOk) {
    return std::nullopt;
  }
  return truth.pose;
}

// The estimator under test: the pose from the readings, warm-started by the closed form.
std::optional<PoseSolution> solve_from_readings(const FullGeometry& g, const JointAngles& beta) {
  PlatformPose warm;
  PoseSolution s;
  if (patent_pose(kNominal, g, beta, warm) != KinStatus::kOk ||
      pose_from_beta(g, beta, warm, {}, s) != KinStatus::kOk) {
    return std::nullopt;
  }
  return s;
}

TEST(FullPoseSolver, OnTheNominalMountItIsThePatentsEstimate) {
  const FullGeometry g(nominal_full_geometry(kNominal));
  std::mt19937_64 rng(7);
  for (int k = 0; k < 2000; ++k) {
    JointAngles alpha{};
    ASSERT_EQ(solve_ik(kNominal, {}, random_pointing(rng), alpha), KinStatus::kOk);
    const auto s = solve_from_readings(g, alpha);
    ASSERT_TRUE(s);
    EXPECT_LE(s->iterations, 2);  // the closed form is the answer already
    PointingEstimate patent;
    ASSERT_EQ(estimate_pointing(kNominal, alpha, patent), KinStatus::kOk);
    EXPECT_LT(great_circle_rad(rf_boresight(g, s->pose), patent.boresight), 1e-12);
  }
}

TEST(FullPoseSolver, RecoversThePoseOfAMountAsBuiltFromBothSides) {
  std::mt19937_64 rng(11);
  for (int mount = 0; mount < 20; ++mount) {
    const FullGeometry g(built_mount(rng));
    for (int k = 0; k < 100; ++k) {
      JointAngles alpha{};
      ASSERT_EQ(solve_ik(kNominal, {}, random_pointing(rng), alpha), KinStatus::kOk);
      const auto truth = true_pose(g, alpha);
      ASSERT_TRUE(truth);
      const auto s = solve_from_readings(g, beta_readings(g, alpha, *truth));
      ASSERT_TRUE(s) << mount << " " << k;
      EXPECT_LE(s->iterations, 6);
      EXPECT_LT((s->pose.position_m - truth->position_m).norm(), 1e-10);
      EXPECT_LT((s->pose.rotation - truth->rotation).norm(), 1e-10);
    }
  }
}

// What the full model is for: the patent's estimator misses the as-built geometry by a
// measurable angle, the full solve does not.
TEST(FullPoseSolver, RemovesWhatThePatentsEstimatorMissesOnAMountAsBuilt) {
  std::mt19937_64 rng(5);
  const FullGeometry g(built_mount(rng));
  double patent_worst_rad = 0.0, full_worst_rad = 0.0;
  for (int k = 0; k < 200; ++k) {
    JointAngles alpha{};
    ASSERT_EQ(solve_ik(kNominal, {}, random_pointing(rng), alpha), KinStatus::kOk);
    const auto truth = true_pose(g, alpha);
    ASSERT_TRUE(truth);
    const Vec3 true_boresight = rf_boresight(g, *truth);
    const JointAngles beta = beta_readings(g, alpha, *truth);
    PointingEstimate patent;
    ASSERT_EQ(estimate_pointing(kNominal, beta, patent), KinStatus::kOk);
    const auto s = solve_from_readings(g, beta);
    ASSERT_TRUE(s);
    patent_worst_rad =
        std::max(patent_worst_rad, great_circle_rad(patent.boresight, true_boresight));
    full_worst_rad =
        std::max(full_worst_rad, great_circle_rad(rf_boresight(g, s->pose), true_boresight));
  }
  EXPECT_GT(patent_worst_rad, deg_to_rad(0.05));
  EXPECT_LT(full_worst_rad, 1e-10);
}

TEST(FullPoseSolver, BadInputGivesAStatusAndLeavesTheSolution) {
  const FullGeometry g(nominal_full_geometry(kNominal));
  PoseSolution s;
  s.iterations = -1;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(pose_from_beta(g, {0.5, nan, 0.5}, {}, {}, s), KinStatus::kInvalidInput);
  EXPECT_EQ(pose_from_alpha(g, {0.5, 0.5, INFINITY}, {}, {}, s), KinStatus::kInvalidInput);
  // Newton that has not closed the legs when its iterations run out: no pose.
  PlatformPose far;
  far.rotation = Eigen::AngleAxisd(0.7, Vec3(1.0, 0.3, 0.2).normalized()).toRotationMatrix();
  far.position_m = Vec3(0.05, -0.04, 0.2);
  PoseSolverSettings one_step;
  one_step.max_iterations = 1;
  EXPECT_EQ(pose_from_beta(g, {0.6, 0.6, 0.6}, far, one_step, s), KinStatus::kUnreachable);
  EXPECT_EQ(s.iterations, -1);
  // The same from the patent's start closes in one step.
  PlatformPose warm;
  ASSERT_EQ(patent_pose(kNominal, g, {0.6, 0.6, 0.6}, warm), KinStatus::kOk);
  EXPECT_EQ(pose_from_beta(g, {0.6, 0.6, 0.6}, warm, one_step, s), KinStatus::kOk);
}

TEST(FullGeometry, RefusesAnUnusableModelNamingTheField) {
  FullGeometryParams p = nominal_full_geometry(kNominal);
  p.legs[1].upper_axis = Vec3::Zero();
  EXPECT_EQ(validate(p), "legs[1].upper_axis: expected a direction");
  p = nominal_full_geometry(kNominal);
  p.legs[2].lower_axis = Vec3(-0.5, -0.5 * std::sqrt(3.0), 0.0);  // along its hinge direction
  EXPECT_EQ(validate(p).rfind("legs[2].lower_axis: expected an axis across", 0), 0u);
  p = nominal_full_geometry(kNominal);
  p.legs[0].lower_link_m = -0.3;
  EXPECT_EQ(validate(p), "legs[0].lower_link_m: expected > 0 m");
  p = nominal_full_geometry(kNominal);
  p.boresight_offset_rad.x() = 0.2;
  EXPECT_EQ(validate(p), "boresight_offset_rad: expected within ±0.1 rad on each axis");
  EXPECT_THROW(FullGeometry{p}, std::invalid_argument);
  EXPECT_EQ(validate(nominal_full_geometry(kNominal)), "");
}

TEST(FullGeometry, AReadingIsTheAngleItPlacesTheMiddleJointAt) {
  std::mt19937_64 rng(3);
  const FullGeometry g(built_mount(rng));
  for (int i = 0; i < 3; ++i) {
    for (double beta = -1.0; beta < 1.5; beta += 0.1) {
      EXPECT_NEAR(g.measured_beta_rad(i, g.upper_middle_joint_m(i, beta)), beta, 1e-13);
    }
  }
}

TEST(FullPoseSolver, AllocatesNothing) {
  std::mt19937_64 rng(2);
  const FullGeometry g(built_mount(rng));
  JointAngles alpha{};
  ASSERT_EQ(solve_ik(kNominal, {}, {1.0, 0.8}, alpha), KinStatus::kOk);
  const long before = zenith::testing::allocation_count();
  PlatformPose warm;
  PoseSolution s;
  ASSERT_EQ(patent_pose(kNominal, g, alpha, warm), KinStatus::kOk);
  ASSERT_EQ(pose_from_alpha(g, alpha, warm, {}, s), KinStatus::kOk);
  ASSERT_EQ(pose_from_beta(g, beta_readings(g, alpha, s.pose), warm, {}, s), KinStatus::kOk);
  EXPECT_EQ(zenith::testing::allocation_count(), before);
}

}  // namespace
}  // namespace zenith::ctl
