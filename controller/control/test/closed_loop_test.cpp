// The control law closed around the simple mount model: accuracy in both modes, the workspace
// loop against drive-side errors, no limit cycle from backlash, and the figures of
// docs/control-tuning.md held to bounds (the doc quotes the measured values).
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "controller/control/scenarios.hpp"
#include "controller/kinematics/inverse_kinematics.hpp"

namespace zenith::ctl {
namespace {

// Typical drive-side errors (backlash 2.5', 20 Hz position loops), ideal geometry, 16-bit β.
SimpleMountModelParams typical() { return {}; }

SimpleMountModelParams with_drive_offsets() {
  SimpleMountModelParams p;
  p.drive_zero_offset_rad = {deg_to_rad(0.05), deg_to_rad(-0.03), deg_to_rad(0.02)};
  return p;
}

double rms_deg(Scenario s, ControlMode mode, const SimpleMountModelParams& plant) {
  return rad_to_deg(run_scenario(s, mode, ControlConfig{}, plant).stats.rms_error_rad());
}

struct Bound {
  Scenario scenario;
  double workspace_rms_deg;  ///< the whole-system target is 0.01° RMS
  double workspace_max_deg;
};

constexpr Bound kBounds[] = {
    {Scenario::kRamp, 0.003, 0.005},
    {Scenario::kPassNearZenith, 0.004, 0.03},
    {Scenario::kPassZenith, 0.004, 0.03},
    {Scenario::kStep, 0.015, 0.08},   // a 1° slew: the backlash reversal at its start dominates
    {Scenario::kHold, 0.032, 0.032},  // at rest: dead zone + β quantisation bound the error
};

TEST(ClosedLoop, WorkspaceModeMeetsTheTargetOnATypicalPlant) {
  for (const Bound& b : kBounds) {
    const ScenarioResult r = run_scenario(b.scenario, ControlMode::kWorkspace, {}, typical());
    EXPECT_LT(rad_to_deg(r.stats.rms_error_rad()), b.workspace_rms_deg) << to_string(b.scenario);
    EXPECT_LT(rad_to_deg(r.stats.max_error_rad), b.workspace_max_deg) << to_string(b.scenario);
    EXPECT_EQ(r.stats.estimate_invalid_cycles, 0u) << to_string(b.scenario);
  }
}

// The prior art cannot see the backlash: its error is about half the gap through the IK's
// Jacobian, 0.08°, whatever the trajectory.
TEST(ClosedLoop, JointModeShowsTheBacklash) {
  for (Scenario s : {Scenario::kRamp, Scenario::kPassNearZenith, Scenario::kPassZenith}) {
    const double rms = rms_deg(s, ControlMode::kJoint, typical());
    EXPECT_GT(rms, 0.04) << to_string(s);
    EXPECT_LT(rms, 0.15) << to_string(s);
  }
}

// Drive-side zero offsets per leg: invisible to the joint loop, removed by the workspace loop.
TEST(ClosedLoop, WorkspaceModeBeatsJointModeWithPerLegOffsets) {
  for (Scenario s : {Scenario::kRamp, Scenario::kPassNearZenith, Scenario::kPassZenith}) {
    const double joint = rms_deg(s, ControlMode::kJoint, with_drive_offsets());
    const double workspace = rms_deg(s, ControlMode::kWorkspace, with_drive_offsets());
    EXPECT_GT(joint, 0.08) << to_string(s);
    EXPECT_LT(workspace, 0.004) << to_string(s);
    EXPECT_GT(joint, 20.0 * workspace) << to_string(s);
  }
}

// An upper-side error (β offset) enters the feedback directly: the workspace loop follows it.
// The table of DESIGN.md §2, shown.
TEST(ClosedLoop, WorkspaceModeCannotRemoveAnUpperEncoderOffset) {
  SimpleMountModelParams p = typical();
  p.drive.backlash_rad = 0.0;
  p.beta_offset_rad = {deg_to_rad(0.03), 0.0, 0.0};
  const double workspace = rms_deg(Scenario::kRamp, ControlMode::kWorkspace, p);
  const double joint = rms_deg(Scenario::kRamp, ControlMode::kJoint, p);
  EXPECT_GT(workspace, 0.03);
  EXPECT_LT(joint, 0.005);
}

// At rest, with quantised β and backlash, the targets settle and stay: no hunting across the
// gear's gap, at poses over the whole workspace, with or without a drive offset.
TEST(ClosedLoop, NoLimitCycleFromBacklashAtRest) {
  constexpr std::int64_t kSecond = 1'000'000'000;
  for (int i = 0; i < 12; ++i) {
    const double az = 17.0 + 47.0 * i, el = 12.0 + (i * 37) % 78;
    SimpleMountModelParams p = i % 2 ? with_drive_offsets() : typical();
    p.drive.backlash_rad = deg_to_rad((2.0 + 0.1 * i) / 60.0);
    ControlConfig c;
    ClosedLoop loop(c, p, boresight_from_pointing({deg_to_rad(az), deg_to_rad(el)}), 0);
    // Arrive from a slew, so that the gears are loaded as after a real move.
    ASSERT_TRUE(loop.command(PointToCommand{
                                 {deg_to_rad(-az - 1.3), deg_to_rad(el < 89.0 ? el + 0.7 : 88.0)}})
                    .accepted);
    loop.run_until(15 * kSecond);
    TrackingStats settled;
    loop.run_until(60 * kSecond, &settled, 15 * kSecond);
    EXPECT_EQ(settled.target_reversals, 0u) << "az " << az << " el " << el;
    EXPECT_LT(rad_to_deg(settled.target_span_rad), 1e-4) << "az " << az << " el " << el;
    EXPECT_LT(rad_to_deg(settled.max_error_rad), 0.032) << "az " << az << " el " << el;
  }
}

// With β noise (0.3 LSB, as the plant emulator's encoders) the integrator dithers inside the
// gap; the pointing stays put to well under the target.
// The rest dead zone is as wide as the estimate's quantisation anywhere in the workspace: with
// every β off by up to half a count, the estimate moves by at most (LSB/2)·max_s |G s| (G the
// estimate's sensitivity to β, the pseudo-inverse of the IK Jacobian, s a corner of the cube).
TEST(ClosedLoop, DeadZoneCoversTheEstimateQuantisation) {
  const ControlConfig c;
  const double half_lsb = 0.5 * kTwoPi / 65536.0;
  double worst = 0.0;
  for (double el = 10.0; el <= 90.0; el += 2.0) {
    for (double az = 0.0; az < 360.0; az += 3.0) {
      const Pointing p{deg_to_rad(az), deg_to_rad(el)};
      JointAngles alpha{};
      ASSERT_EQ(solve_ik(c.geometry, c.workspace, p, alpha), KinStatus::kOk);
      const auto j = ik_jacobian(
          c.geometry, mid_plane_normal_from_boresight(boresight_from_pointing(p)), alpha);
      const Eigen::Matrix<double, 2, 3> g = (j.transpose() * j).inverse() * j.transpose();
      for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector3d s(corner & 1 ? 1.0 : -1.0, corner & 2 ? 1.0 : -1.0,
                                corner & 4 ? 1.0 : -1.0);
        worst = std::max(worst, half_lsb * (g * s).norm());
      }
    }
  }
  EXPECT_LE(worst, c.gains.rest_deadzone_rad);
  EXPECT_GT(worst, 0.9 * c.gains.rest_deadzone_rad);  // and not much wider than it needs to be
}

TEST(ClosedLoop, BetaNoiseAtRestStaysInsideTheGap) {
  SimpleMountModelParams p = typical();
  p.beta_noise_rad = 2.9e-5;
  const ScenarioResult r = run_scenario(Scenario::kHold, ControlMode::kWorkspace, {}, p);
  EXPECT_LT(rad_to_deg(r.stats.rms_error_rad()), 0.006);
  EXPECT_LT(rad_to_deg(r.stats.max_error_rad), 0.01);
  EXPECT_LT(rad_to_deg(r.stats.target_span_rad), 1.5 * 2.5 / 60.0);
  const ScenarioResult pass = run_scenario(Scenario::kPassZenith, ControlMode::kWorkspace, {}, p);
  EXPECT_LT(rad_to_deg(pass.stats.rms_error_rad()), 0.004);
}

}  // namespace
}  // namespace zenith::ctl
