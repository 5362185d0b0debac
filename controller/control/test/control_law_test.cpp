// Behaviour of the control law beyond accuracy: start without moving, bumpless mode switching,
// anti-windup, invalid estimates, workspace limits, and no allocation per cycle.
#include "controller/control/control_law.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "controller/control/closed_loop.hpp"
#include "controller/kinematics/inverse_kinematics.hpp"
#include "tools/testing/allocation_counter.hpp"

namespace zenith::ctl {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;
// At rest the integrator stops once the quantised error is inside the dead zone (0.016°), and
// the quantised estimate is within 0.015° of the truth (16-bit β): the error at rest is bounded
// by their sum (docs/control-tuning.md).
constexpr double kRestBoundDeg = 0.032;

SimpleMountModelParams with_drive_offsets() {
  SimpleMountModelParams p;
  p.drive_zero_offset_rad = {deg_to_rad(0.05), deg_to_rad(-0.03), deg_to_rad(0.02)};
  return p;
}

// A great-circle track at 0.5°/s starting at `t0`, `seconds` long.
ProgramTrackCommand ramp(std::int64_t t0, int seconds, double az_deg = 200.0) {
  ProgramTrackCommand table;
  for (int i = 0; i <= seconds; ++i) {
    table.points.push_back({t0 + i * kSecond, {deg_to_rad(az_deg), deg_to_rad(30.0 + 0.5 * i)}});
  }
  return table;
}

Vec3 mount(const SitePointing& site) { return mount_boresight_from_site({}, site); }

/// The model at rest pointing at (1.0, 0.8) rad (start: its joints), run up to t = 0; the
/// readings there.
MountReadings at_rest(const ControlConfig& c, SimpleMountModel& model, JointAngles& start) {
  EXPECT_EQ(solve_ik(c.geometry, c.workspace, {1.0, 0.8}, start), KinStatus::kOk);
  model.reset(start, -2 * c.cycle_ns);
  model.sync(-c.cycle_ns);
  return model.sync(0);
}

TEST(ControlLaw, RejectsAnUnusableConfig) {
  ControlConfig c;
  c.cycle_ns = 0;
  EXPECT_THROW(ControlLaw{c}, std::invalid_argument);
}

TEST(ControlLaw, StartsWithoutMoving) {
  for (ControlMode mode : {ControlMode::kJoint, ControlMode::kWorkspace}) {
    ControlConfig c;
    SimpleMountModelParams p = with_drive_offsets();
    p.drive.backlash_rad = 0.0;
    SimpleMountModel model(p);
    JointAngles start{};
    MountReadings r = at_rest(c, model, start);
    ControlLaw law(c);
    ASSERT_TRUE(law.command(ModeCommand{mode}, AcuState::kDisabled, 0).accepted);
    law.reset({r.sync_ns, r.beta, r.alpha_actual_rad, true});
    ControlOutputs out;
    for (int k = 1; k <= 100; ++k) {
      r = model.sync(k * c.cycle_ns);
      law.step({r.sync_ns, r.beta, r.alpha_actual_rad, true}, out);
      model.set_targets(out.target_rad);
      for (int j = 0; j < 3; ++j) {
        // In workspace mode the hold is the β pose and the integrator starts on the offset
        // the β estimate sees, so the targets stay at the drives' position actual.
        EXPECT_NEAR(out.target_rad[j], start[j], deg_to_rad(2e-4)) << to_string(mode) << k;
      }
      EXPECT_EQ(out.mode, mode);
    }
  }
}

// The tracking offset o moves the pointing to r' = Exp_r(o): the β estimate settles o away from
// the trajectory's r (which the outputs still report), and a zero offset changes nothing.
TEST(ControlLaw, ReferenceOffsetMovesThePointingByIt) {
  ControlConfig c;
  SimpleMountModelParams p = with_drive_offsets();
  p.drive.backlash_rad = 0.0;
  const Vec2 offset_rad{deg_to_rad(0.2), deg_to_rad(-0.1)};
  Vec2 settled_rad[2];
  for (int run = 0; run < 2; ++run) {
    SimpleMountModel model(p);
    JointAngles start{};
    MountReadings r = at_rest(c, model, start);
    ControlLaw law(c);
    law.reset({r.sync_ns, r.beta, r.alpha_actual_rad, true});
    const Vec3 held = law.trajectory().evaluate(0).boresight;
    ControlOutputs out;
    for (int k = 1; k <= 1000; ++k) {
      r = model.sync(k * c.cycle_ns);
      ControlInputs in{r.sync_ns, r.beta, r.alpha_actual_rad, true};
      if (run == 1 && k > 100) in.reference_offset_rad = offset_rad;
      law.step(in, out);
      model.set_targets(out.target_rad);
      EXPECT_EQ(out.commanded.boresight, held);
    }
    settled_rad[run] = pointing_error_rad(held, out.beta_estimate);
  }
  EXPECT_LT(rad_to_deg(settled_rad[0].norm()), kRestBoundDeg);
  EXPECT_LT(rad_to_deg((settled_rad[1] - offset_rad).norm()), kRestBoundDeg);
  EXPECT_GT(rad_to_deg((settled_rad[1] - settled_rad[0]).norm()), 0.15);
}

// Switch modes in the middle of a track with drive offsets (the correction is 0.1°): the
// targets keep their position and their rate, and the joint acceleration stays as small as the
// track's own.
TEST(ControlLaw, ModeSwitchingIsBumpless) {
  ControlConfig c;
  ClosedLoop loop(c, with_drive_offsets(), mount({deg_to_rad(200.0), deg_to_rad(30.0)}), 0);
  ASSERT_TRUE(loop.command(ramp(kSecond, 60)).accepted);
  loop.run_until(15 * kSecond);
  // Largest joint acceleration of the targets (second difference) up to `until_ns`; the last
  // two targets carry over between calls so that no window starts with a false step.
  JointAngles t0 = loop.outputs().target_rad;
  JointAngles t1 = loop.cycle().target_rad;
  auto max_accel_around = [&](std::int64_t until_ns) {
    double worst = 0.0;
    while (loop.now_ns() < until_ns) {
      const JointAngles t2 = loop.cycle().target_rad;
      for (int j = 0; j < 3; ++j) {
        worst = std::max(worst, std::abs(t2[j] - 2.0 * t1[j] + t0[j]) / 1e-4);  // rad/s²
      }
      t0 = t1;
      t1 = t2;
    }
    return worst;
  };
  const double before = max_accel_around(20 * kSecond);
  ASSERT_LT(loop.outputs().correction_rad.norm(), deg_to_rad(0.5));
  ASSERT_GT(loop.outputs().correction_rad.norm(), deg_to_rad(0.05));  // something to hand over
  ASSERT_TRUE(loop.command(ModeCommand{ControlMode::kJoint}).accepted);
  const double to_joint = max_accel_around(26 * kSecond);
  EXPECT_EQ(loop.outputs().mode, ControlMode::kJoint);
  EXPECT_LT(loop.outputs().correction_rad.norm(), deg_to_rad(0.01));  // bled out
  ASSERT_TRUE(loop.command(ModeCommand{ControlMode::kWorkspace}).accepted);
  const double to_workspace = max_accel_around(34 * kSecond);
  EXPECT_EQ(loop.outputs().mode, ControlMode::kWorkspace);
  EXPECT_LT(loop.last_error_rad(), deg_to_rad(0.01));  // and the loop has taken over again
  // Quantisation already moves the targets a little each cycle; the switches add no more than
  // a fraction of a degree per second squared.
  // (Measured: 5.7°/s² before, 1.4 in the window to joint mode, 5.5 back; a step in the targets
  // would show the limiter's 20°/s².)
  EXPECT_LT(to_joint, before + deg_to_rad(0.5)) << before;
  EXPECT_LT(to_workspace, before + deg_to_rad(0.5)) << before;
}

// Conditional integration: while the joint limiter holds the targets back (here a slow joint
// rate limit and an acquisition), the integrator does not move, so nothing overshoots after.
TEST(ControlLaw, NoWindupWhileTheTargetsAreLimited) {
  ControlConfig c;
  c.joints.max_rate_rad_s = deg_to_rad(0.5);
  ClosedLoop loop(c, with_drive_offsets(), mount({deg_to_rad(150.0), deg_to_rad(45.0)}), 0);
  loop.run_until(5 * kSecond);
  // A slew far faster than the joints may go.
  ASSERT_TRUE(loop.command(PointToCommand{{deg_to_rad(150.0), deg_to_rad(60.0)}}).accepted);
  Vec2 integrator = loop.outputs().integrator_rad;
  int limited = 0;
  while (loop.now_ns() < 60 * kSecond) {
    const ControlOutputs& o = loop.cycle();
    if (o.flags.target_limited()) {
      ++limited;
      EXPECT_EQ(o.integrator_rad, integrator) << loop.now_ns();
    }
    integrator = o.integrator_rad;
  }
  EXPECT_GT(limited, 500);
  // Arrived, without a wound-up integrator carrying it past.
  TrackingStats after;
  loop.run_until(70 * kSecond, &after, 0);
  EXPECT_LT(rad_to_deg(after.max_error_rad), kRestBoundDeg);
}

// The clamp bounds the integrator; once the error it could not cover goes away, recovery is
// quick because nothing wound up beyond the limit.
TEST(ControlLaw, IntegratorClampAndRecovery) {
  ControlConfig c;
  // Room for the backlash (up to 0.08°) but not for a 0.2° drive offset (≈ 0.5° of correction).
  c.gains.integrator_limit_rad = deg_to_rad(0.15);
  SimpleMountModelParams p;
  p.drive_zero_offset_rad = {deg_to_rad(0.2), 0.0, 0.0};
  ClosedLoop loop(c, p, mount({deg_to_rad(100.0), deg_to_rad(50.0)}), 0);
  loop.run_until(10 * kSecond);
  ASSERT_TRUE(loop.command(HoldCommand{}).accepted);
  loop.run_until(15 * kSecond);
  EXPECT_TRUE(loop.outputs().flags.integrator_clamped);
  EXPECT_NEAR(loop.outputs().integrator_rad.norm(), c.gains.integrator_limit_rad, 1e-12);
  EXPECT_GT(loop.last_error_rad(), deg_to_rad(0.1));
  loop.model().set_drive_zero_offset_rad({0.0, 0.0, 0.0});
  loop.run_until(17 * kSecond);
  EXPECT_LT(loop.last_error_rad(), deg_to_rad(kRestBoundDeg));
  EXPECT_FALSE(loop.outputs().flags.integrator_clamped);
}

// Without a usable β the loop holds its correction and keeps following the trajectory; the
// flag says so, and the loop picks up again when β returns.
TEST(ControlLaw, InvalidOrStaleBetaHoldsTheCorrection) {
  ControlConfig c;
  ClosedLoop loop(c, with_drive_offsets(), mount({deg_to_rad(200.0), deg_to_rad(30.0)}), 0);
  ASSERT_TRUE(loop.command(ramp(kSecond, 40)).accepted);
  loop.run_until(10 * kSecond);
  const Vec2 held = loop.outputs().integrator_rad;
  ReadingFaults faults;
  faults.beta_invalid[1] = true;
  loop.set_faults(faults);
  for (int k = 0; k < 50; ++k) {
    const ControlOutputs& o = loop.cycle();
    EXPECT_TRUE(o.flags.estimate_invalid);
    EXPECT_EQ(o.integrator_rad, held);
    EXPECT_EQ(o.correction_rad, held);
    EXPECT_EQ(o.pointing_error_rad, Vec2::Zero());
  }
  EXPECT_LT(loop.last_error_rad(), deg_to_rad(0.02));  // the held correction still fits
  faults = {};
  faults.beta_frozen = true;  // no new frames: valid for max_beta_age_ns, then stale
  loop.set_faults(faults);
  int valid_cycles = 0;
  for (int k = 0; k < 20; ++k) valid_cycles += !loop.cycle().flags.estimate_invalid;
  EXPECT_EQ(valid_cycles, 2);  // 30 ms of age allowed; samples were up to 10.6 ms old
  loop.set_faults({});
  loop.run_until(14 * kSecond);
  EXPECT_FALSE(loop.outputs().flags.estimate_invalid);
  EXPECT_LT(loop.last_error_rad(), deg_to_rad(0.01));
}

// A correction that would take the pointing out of the workspace: the IK refuses, the last
// valid target is held and flagged, and the integrator does not run away.
TEST(ControlLaw, WorkspaceLimitHoldsTheLastValidTarget) {
  ControlConfig c;
  // The drives believe they are 0.1° lower than they are on every leg: at mount el 10.02° the
  // loop must command below 10° to put the boresight where it should be.
  SimpleMountModelParams p;
  p.drive.backlash_rad = 0.0;
  const Pointing low{deg_to_rad(180.0), deg_to_rad(10.05)};
  JointAngles at{}, above{};
  ASSERT_EQ(solve_ik(c.geometry, c.workspace, low, at), KinStatus::kOk);
  ASSERT_EQ(solve_ik(c.geometry, c.workspace, {low.az_rad, low.el_rad + deg_to_rad(0.15)}, above),
            KinStatus::kOk);
  for (int j = 0; j < 3; ++j) p.drive_zero_offset_rad[j] = above[j] - at[j];
  ClosedLoop loop(c, p, boresight_from_pointing(low), 0);
  ASSERT_TRUE(
      loop.command(PointToCommand{site_pointing_from_mount({}, boresight_from_pointing(low))})
          .accepted);
  loop.run_until(5 * kSecond);
  const ControlOutputs o = loop.outputs();
  EXPECT_TRUE(o.flags.workspace_limited);
  EXPECT_NE(o.ik_status, KinStatus::kOk);
  const JointAngles held = o.target_rad;
  const Vec2 integrator = o.integrator_rad;
  loop.run_until(8 * kSecond);
  EXPECT_EQ(loop.outputs().target_rad, held);
  EXPECT_EQ(loop.outputs().integrator_rad, integrator);
  EXPECT_GT(pointing_from_boresight(boresight_from_pointing(low)).el_rad, deg_to_rad(10.0));
}

// A long table is validated and splined off the loop (prepare), then swapped in (apply) without
// touching the heap.
TEST(ControlLaw, PrepareOffTheLoopApplyWithoutAllocation) {
  ControlConfig c;
  ClosedLoop loop(c, with_drive_offsets(), mount({deg_to_rad(200.0), deg_to_rad(30.0)}), 0);
  loop.run_until(kSecond);
  PreparedCommand prepared = ControlLaw::prepare(c, ramp(2 * kSecond, 60), AcuState::kOperational,
                                                 loop.now_ns(), loop.outputs().commanded.boresight);
  ASSERT_TRUE(prepared.result.accepted) << prepared.result.reason;
  const long before = zenith::testing::allocation_count();
  const ValidationResult r = loop.law().apply(std::move(prepared), loop.now_ns());
  EXPECT_EQ(zenith::testing::allocation_count(), before);
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(loop.law().trajectory().kind(), TrajectoryKind::kProgramTrack);
  TrackingStats stats;
  loop.run_until(40 * kSecond, &stats, 5 * kSecond);
  EXPECT_LT(rad_to_deg(stats.rms_error_rad()), 0.004);
  // A refused command changes nothing.
  PreparedCommand refused = ControlLaw::prepare(c, PointToCommand{{0.0, -1.0}}, AcuState::kFault,
                                                loop.now_ns(), loop.outputs().commanded.boresight);
  EXPECT_FALSE(loop.law().apply(std::move(refused), loop.now_ns()).accepted);
  EXPECT_EQ(loop.law().trajectory().kind(), TrajectoryKind::kProgramTrack);
}

TEST(ControlLaw, NoAllocationPerCycle) {
  ControlConfig c;
  ClosedLoop loop(c, with_drive_offsets(), mount({deg_to_rad(200.0), deg_to_rad(30.0)}), 0);
  ASSERT_TRUE(loop.command(ramp(kSecond, 30)).accepted);
  auto count_cycles = [&](int n) {
    const long before = zenith::testing::allocation_count();
    for (int k = 0; k < n; ++k) loop.cycle();
    return zenith::testing::allocation_count() - before;
  };
  EXPECT_EQ(count_cycles(500), 0);  // workspace mode, program track
  ASSERT_TRUE(loop.command(ModeCommand{ControlMode::kJoint}).accepted);
  EXPECT_EQ(count_cycles(200), 0);  // through a mode switch
  ASSERT_TRUE(loop.command(ModeCommand{ControlMode::kWorkspace}).accepted);
  ASSERT_TRUE(loop.command(PointToCommand{{deg_to_rad(10.0), deg_to_rad(60.0)}}).accepted);
  ReadingFaults faults;
  faults.beta_invalid[2] = true;
  loop.set_faults(faults);
  EXPECT_EQ(count_cycles(100), 0);  // slewing, estimate invalid
  loop.set_faults({});
  ASSERT_TRUE(loop.command(StowCommand{}).accepted);
  EXPECT_EQ(count_cycles(300), 0);
  // The counter sees allocations at all.
  const long before = zenith::testing::allocation_count();
  EXPECT_FALSE(loop.command(PointToCommand{{0.0, -1.0}}).accepted);  // builds a message
  EXPECT_GT(zenith::testing::allocation_count(), before);
}

}  // namespace
}  // namespace zenith::ctl
