// The virtual-work map and the linearisation, each against a finite difference through the
// forward solver: gravity torques = -dU/dalpha, a point force's torques = d(work)/dalpha,
// dbeta/dalpha, and the reflected inertia against the kinetic energy; the middle joints' forces
// against the platform's equilibrium.
#include "plant/physics/mechanism_statics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <vector>

#include "plant/physics/payload.hpp"

namespace zenith::plant {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kFdStep_rad = 1e-5;

// Ideal IK of the nominal mount, for test poses.
JointAngles ideal_ik(double zenith_rad, double azimuth_rad) {
  return nominal_joint_angles(zenith_rad, azimuth_rad);
}

MechanismGeometry erroneous() {
  GeometryErrors e;
  e.legs[0].lower_link_error_m = 1e-4;
  e.legs[1].upper_hinge_offset_m = {5e-5, -3e-5, 2e-5};
  e.legs[2].lower_axis_tilt_rad = {2e-4, -1e-4};
  e.upper_hinge_radius_error_m = -4e-5;
  return MechanismGeometry::with_errors(e);
}

struct Case {
  const char* name;
  double zenith_deg, azimuth_deg;
  std::array<double, 3> extra_deg;  // asymmetric offsets on top of the IK
};

const std::vector<Case> kCases = {
    {"home", 0, 0, {0, 0, 0}},
    {"el60_az0", 30, 0, {0, 0, 0}},
    {"el30_az100", 60, 100, {0, 0, 0}},
    {"el15_az200_asym", 75, 200, {0.5, -0.3, 0.2}},
};

class Statics : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    const Case& c = GetParam();
    alpha = ideal_ik(c.zenith_deg * kDeg, c.azimuth_deg * kDeg);
    for (std::size_t i = 0; i < 3; ++i) alpha[i] += c.extra_deg[i] * kDeg;
    ForwardSolver solver(geometry);
    result = solver.solve(alpha);
    ASSERT_EQ(result.status, SolveStatus::ok);
    lin = linearise(geometry, alpha, result.pose, result.beta_rad);
    ASSERT_TRUE(lin.valid);
  }
  // The solution at alpha + step e_j (walked from alpha: same branch).
  ForwardResult solve_moved(int j, double step) const {
    ForwardSolver solver(geometry);
    solver.solve(alpha);
    JointAngles a = alpha;
    a[static_cast<std::size_t>(j)] += step;
    return solver.solve(a);
  }

  MechanismGeometry geometry = erroneous();
  JointAngles alpha{};
  ForwardResult result;
  MechanismLinearisation lin;
};

TEST_P(Statics, GravityTorquesAreMinusTheGradientOfThePotentialEnergy) {
  PayloadParams payload;
  payload.com_upper_m = {0.02, -0.01, 0.12};
  const Wrench w = gravity_wrench(payload, result.pose);
  const Eigen::Vector3d tau = joint_torques_Nm(lin.pose_rate, w.force_N, w.moment_Nm);
  for (int j = 0; j < 3; ++j) {
    const ForwardResult plus = solve_moved(j, kFdStep_rad);
    const ForwardResult minus = solve_moved(j, -kFdStep_rad);
    ASSERT_EQ(plus.status, SolveStatus::ok);
    ASSERT_EQ(minus.status, SolveStatus::ok);
    const double du =
        potential_energy_J(payload, plus.pose) - potential_energy_J(payload, minus.pose);
    const double expected = -du / (2.0 * kFdStep_rad);
    EXPECT_NEAR(tau[j], expected, 1e-6 * tau.cwiseAbs().maxCoeff() + 1e-9) << "joint " << j;
  }
  EXPECT_GT(tau.cwiseAbs().maxCoeff(), 1.0);  // a real load, not a trivial zero
}

TEST_P(Statics, PointForceTorquesAreTheDerivativeOfItsWork) {
  const Eigen::Vector3d point_upper(0.03, 0.05, 0.15);
  const Eigen::Vector3d force(12.0, -7.0, 3.0);
  const Wrench w = point_force_wrench(result.pose, point_upper, force);
  const Eigen::Vector3d tau = joint_torques_Nm(lin.pose_rate, w.force_N, w.moment_Nm);
  const auto work = [&](const PlatformPose& pose) {
    return force.dot(pose.position_m + pose.rotation * point_upper);
  };
  for (int j = 0; j < 3; ++j) {
    const double expected =
        (work(solve_moved(j, kFdStep_rad).pose) - work(solve_moved(j, -kFdStep_rad).pose)) /
        (2.0 * kFdStep_rad);
    EXPECT_NEAR(tau[j], expected, 1e-6 * tau.cwiseAbs().maxCoeff() + 1e-9) << "joint " << j;
  }
}

// The middle joints' forces hold the platform in equilibrium, and none turns an upper link about
// its free hinge.
TEST_P(Statics, MiddleJointForcesBalanceTheWrenchAndLeaveTheUpperHingesFree) {
  const Eigen::Vector3d force(12.0, -7.0, -50.0);
  const Eigen::Vector3d moment(1.5, 2.0, -0.5);
  const auto f = middle_joint_forces_N(lin, force, moment);
  Eigen::Vector3d sum_force = force;
  Eigen::Vector3d sum_moment = moment;
  const PlatformPose& pose = result.pose;
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Eigen::Vector3d g = geometry.lower_middle_joint_m(i, alpha[k]);
    sum_force += f[k];
    sum_moment += (g - pose.position_m).cross(f[k]);
    const Eigen::Vector3d q = pose.position_m + pose.rotation * geometry.leg(i).upper_hinge_m;
    const Eigen::Vector3d t = pose.rotation * geometry.leg(i).upper_axis;
    EXPECT_NEAR(((g - q).cross(f[k])).dot(t), 0.0, 1e-12) << "leg " << i;
    EXPECT_GT(f[k].norm(), 1.0) << "leg " << i;
  }
  EXPECT_LT(sum_force.norm(), 1e-10);
  EXPECT_LT(sum_moment.norm(), 1e-11);
}

TEST_P(Statics, BetaRateMatchesAFiniteDifference) {
  for (int j = 0; j < 3; ++j) {
    const ForwardResult plus = solve_moved(j, kFdStep_rad);
    const ForwardResult minus = solve_moved(j, -kFdStep_rad);
    for (int i = 0; i < 3; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double expected = (plus.beta_rad[k] - minus.beta_rad[k]) / (2.0 * kFdStep_rad);
      EXPECT_NEAR(lin.beta_rate(i, j), expected, 1e-6) << "dbeta_" << i << "/dalpha_" << j;
    }
  }
}

TEST_P(Statics, ReflectedInertiaIsTheKineticEnergyOfEachJointsMotion) {
  const PayloadParams payload;
  const Matrix6d m6 = spatial_inertia_about_c(payload, result.pose);
  const Eigen::Matrix3d mq = lin.pose_rate.transpose() * m6 * lin.pose_rate;
  for (int j = 0; j < 3; ++j) {
    // Platform twist for a unit rate of joint j, by central differences of the pose.
    const PlatformPose p1 = solve_moved(j, kFdStep_rad).pose;
    const PlatformPose p0 = solve_moved(j, -kFdStep_rad).pose;
    const Eigen::Vector3d v_c = (p1.position_m - p0.position_m) / (2.0 * kFdStep_rad);
    const Eigen::AngleAxisd turn(p1.rotation * p0.rotation.transpose());
    const Eigen::Vector3d omega = turn.angle() * turn.axis() / (2.0 * kFdStep_rad);
    const Eigen::Vector3d s = result.pose.rotation * payload.com_upper_m;
    const Eigen::Vector3d v_com = v_c + omega.cross(s);
    const Eigen::Matrix3d i_com = result.pose.rotation * payload.inertia_com_kg_m2.asDiagonal() *
                                  result.pose.rotation.transpose();
    const double twice_energy = payload.mass_kg * v_com.squaredNorm() + omega.dot(i_com * omega);
    EXPECT_NEAR(mq(j, j), twice_energy, 1e-5 * twice_energy) << "joint " << j;
  }
}

INSTANTIATE_TEST_SUITE_P(Poses, Statics, ::testing::ValuesIn(kCases),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(Statics, SymmetricMechanismMovesBetaWithAlpha) {
  // Mirror symmetry gives beta = alpha, so dbeta/dalpha = I.
  const MechanismGeometry g;
  ForwardSolver solver(g);
  const JointAngles alpha = ideal_ik(40 * kDeg, 70 * kDeg);
  const ForwardResult r = solver.solve(alpha);
  ASSERT_EQ(r.status, SolveStatus::ok);
  const MechanismLinearisation lin = linearise(g, alpha, r.pose, r.beta_rad);
  EXPECT_LT((lin.beta_rate - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-9);
}

}  // namespace
}  // namespace zenith::plant
