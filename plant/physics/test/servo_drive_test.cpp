// The drive: bandwidth of its position loop, CSP following, backlash, compliance, limits, end
// stops, quick stop, brake, faults, what it reports, and its real-time properties.
#include "plant/physics/servo_drive.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "plant/physics/test/drive_test_rig.hpp"
#include "tools/testing/allocation_counter.hpp"

namespace zenith::plant {
namespace {

using test::clean_drive;
using test::DriveRig;
using test::kHome_rad;
using test::kMs;
using test::position_gain;
using test::rigid;

// A small-signal drive: rigid, no feed-forward (the loop alone), limits out of the way.
DriveParams small_signal(double bandwidth_hz) {
  DriveParams p = rigid(clean_drive());
  p.velocity_feedforward = 0.0;
  p.max_acceleration_rad_s2 = 1e4;
  p.position_bandwidth_hz = bandwidth_hz;
  p.velocity_bandwidth_hz = 4.0 * bandwidth_hz;
  return p;
}

class PositionLoopBandwidth : public ::testing::TestWithParam<double> {};

TEST_P(PositionLoopBandwidth, IsThreeDecibelsDownAtTheConfiguredFrequency) {
  const double f = GetParam();
  const DriveParams p = small_signal(f);
  const double at_bandwidth_db = 20.0 * std::log10(position_gain(p, f));
  EXPECT_NEAR(at_bandwidth_db, -3.0, 0.5);
  EXPECT_GT(20.0 * std::log10(position_gain(p, f / 5.0)), -0.6);  // passes below
  EXPECT_LT(20.0 * std::log10(position_gain(p, 3.0 * f)), -6.0);  // rolls off above
}

INSTANTIATE_TEST_SUITE_P(Drive, PositionLoopBandwidth, ::testing::Values(10.0, 20.0, 40.0));

TEST(Drive, DesignModelPutsTheBandwidthWhereConfigured) {
  for (const double ff : {0.0, 1.0}) {
    const LoopDesign d{2000.0, 100.0, 5.0, 2.0 * test::kPi * 2000.0, ff};
    const double kp = position_gain_for_bandwidth(d, 20.0);
    EXPECT_NEAR(position_loop_magnitude(d, kp, 2.0 * test::kPi * 20.0), std::sqrt(0.5), 1e-9);
  }
  // With full acceleration feed-forward and a fast filter the velocity loop is transparent:
  // T = Kp / (s + Kp), Kp = 2 pi f.
  const LoopDesign ideal{2000.0, 100.0, 5.0, 1e9, 1.0};
  EXPECT_NEAR(position_gain_for_bandwidth(ideal, 20.0), 2.0 * test::kPi * 20.0, 1e-3);
}

TEST(Drive, ACompliantJointResonatesAtTheLockedRotorFrequency) {
  // The motor follows its loop; the joint swings on the gear's stiffness: sqrt(k / J_joint).
  DriveParams p = clean_drive();
  p.velocity_feedforward = 0.0;
  p.max_acceleration_rad_s2 = 1e4;
  p.damping_Nm_s_rad = 20.0;
  const double expected_hz =
      std::sqrt(p.stiffness_Nm_rad / test::kLoadInertia_kg_m2) / (2 * test::kPi);
  // Joint / motor amplitude ratio over a sweep: its peak.
  double best_ratio = 0.0;
  double best_hz = 0.0;
  for (double f = 20.0; f <= 45.0; f += 1.0) {
    p.nominal_sync_period_ns = kMs;
    DriveRig rig(p);
    rig.sync_period_ns = kMs;
    rig.enable();
    double mc = 0, ms = 0, jc = 0, js = 0;
    rig.run(
        800 * kMs, [&] { rig.send(kHome_rad + 1e-4 * std::sin(2 * test::kPi * f * rig.time_s())); },
        [&] {
          const double t = rig.time_s();
          if (t < 0.3) return;
          const double c = std::cos(2 * test::kPi * f * t), s = std::sin(2 * test::kPi * f * t);
          mc += (rig.motor() - kHome_rad) * c;
          ms += (rig.motor() - kHome_rad) * s;
          jc += (rig.joint() - kHome_rad) * c;
          js += (rig.joint() - kHome_rad) * s;
        });
    const double ratio = std::hypot(jc, js) / std::hypot(mc, ms);
    if (ratio > best_ratio) {
      best_ratio = ratio;
      best_hz = f;
    }
  }
  EXPECT_NEAR(best_hz, expected_hz, 0.1 * expected_hz);
  EXPECT_GT(best_ratio, 3.0);
}

TEST(Drive, FollowsCspTargetsWithAOnePeriodDelay) {
  DriveRig rig(DriveParams{}, -10.0);
  rig.enable();
  const double speed = 0.05;  // rad/s
  double lag_sum = 0.0, fe_max = 0.0;
  int n = 0;
  rig.run(2000 * kMs, [&] {
    rig.send(kHome_rad + speed * rig.time_s());
    if (rig.time_s() < 1.0) return;
    // At a SYNC the demand has just reached the previous target: one period (10 ms) behind the
    // target latched now.
    lag_sum += rig.target - rig.drive.feedback().position_joint_rad;
    fe_max = std::max(fe_max, std::abs(rig.drive.feedback().following_error_rad));
    ++n;
  });
  EXPECT_NEAR(lag_sum / n, speed * 0.010, 0.05 * speed * 0.010);
  EXPECT_LT(fe_max, 0.05 * speed * 0.010);  // the loop tracks its own demand closely
}

TEST(Drive, BacklashShowsAsHysteresisOfTheDeadBand) {
  DriveParams p = clean_drive();
  p.backlash_arcmin = 10.0;
  p.joint_coulomb_Nm = 0.5;  // keeps the joint where the teeth leave it
  const double b = 10.0 * kRadPerArcmin;
  DriveRig rig(p);
  rig.enable();
  // Triangle: +-0.01 rad at 0.005 rad/s (4 s per leg); (motor - joint) mid-leg each way.
  const double amplitude = 0.01, speed = 0.005;
  double up = 0, down = 0;
  int n_up = 0, n_down = 0;
  double top_motor = -1e9, top_joint = 0, lost_motion = 0;
  bool reversed = false, measured = false;
  rig.run(
      8000 * kMs,
      [&] {
        const double t = rig.time_s();
        const double phase = t * speed;  // rad travelled
        rig.send(kHome_rad + (phase <= 2 * amplitude ? phase - amplitude : 3 * amplitude - phase));
      },
      [&] {
        const double t = rig.time_s();
        const double twist = rig.motor() - rig.joint();
        if (t > 1.0 && t < 3.0) up += twist, ++n_up;
        if (t > 5.0 && t < 7.0) down += twist, ++n_down;
        // Lost motion at the top: how far the motor travels back before the joint follows.
        if (rig.motor() > top_motor) {
          top_motor = rig.motor();
          top_joint = rig.joint();
        } else if (t > 3.5) {
          reversed = true;
        }
        if (reversed && !measured && rig.joint() < top_joint - 1e-6) {
          lost_motion = top_motor - rig.motor();
          measured = true;
        }
      });
  ASSERT_TRUE(measured);
  EXPECT_NEAR(up / n_up - down / n_down, b, 0.02 * b);  // hysteresis width
  EXPECT_NEAR(up / n_up, b / 2, 0.02 * b);
  EXPECT_NEAR(lost_motion, b, 0.05 * b);
}

TEST(Drive, ComplianceDeflectsByTorqueOverStiffness) {
  DriveParams p = clean_drive();
  p.backlash_arcmin = 2.0;
  const double half_b = 1.0 * kRadPerArcmin;
  const auto twist_under = [&](double torque_Nm) {
    DriveRig rig(p, torque_Nm);
    rig.enable();
    rig.hold(1000 * kMs);
    return rig.motor() - rig.joint();
  };
  const double t1 = 20.0, t2 = 80.0;
  const double d1 = twist_under(t1);
  const double d2 = twist_under(t2);
  // The joint is pushed ahead of the motor: delta = -(tau / k + b / 2).
  EXPECT_NEAR(d1, -(t1 / p.stiffness_Nm_rad + half_b), 1e-3 * half_b);
  EXPECT_NEAR(d2 - d1, -(t2 - t1) / p.stiffness_Nm_rad, 0.01 * (t2 - t1) / p.stiffness_Nm_rad);
}

TEST(Drive, SpeedLimitIsRespectedAndReported) {
  DriveParams p = clean_drive();
  p.max_motor_speed_rad_s = 500.0 * 2 * test::kPi / 60.0;  // 500 rpm
  const double limit = p.max_motor_speed_rad_s / p.gear_ratio;
  DriveRig rig(p);
  rig.enable();
  double v_max = 0.0;
  bool flagged = false;
  rig.send(kHome_rad + 0.3);  // a jump: the drive wants to get there at once
  rig.run(1500 * kMs, {}, [&] {
    v_max = std::max(v_max, std::abs(rig.drive.feedback().velocity_joint_rad_s));
    flagged = flagged || rig.drive.feedback().at_limit;
  });
  // The limit clamps the velocity command; the loop settles onto it within 3%.
  EXPECT_LE(v_max, 1.03 * limit);
  EXPECT_GE(v_max, 0.98 * limit);
  EXPECT_TRUE(flagged);
  EXPECT_NEAR(rig.joint(), kHome_rad + 0.3, 1e-4);
}

TEST(Drive, AccelerationLimitIsRespected) {
  DriveParams p = rigid(clean_drive());
  p.max_acceleration_rad_s2 = 2.0;
  DriveRig rig(p);
  rig.enable();
  // The limit rate-limits the velocity command. The joint follows it with the loop's transient
  // (velocity filter lag, a few ms): instantaneous peaks within 20%, 10 ms means within 5%.
  double a_peak = 0.0, a_mean_max = 0.0;
  std::vector<double> v(1, 0.0);
  rig.send(kHome_rad + 0.2);
  rig.run(2000 * kMs, {}, [&] {
    v.push_back(rig.drive.truth().joint_velocity_rad_s);
    const std::size_t k = v.size() - 1;
    a_peak = std::max(a_peak, std::abs(v[k] - v[k - 1]) / 1e-3);
    if (k >= 10) a_mean_max = std::max(a_mean_max, std::abs(v[k] - v[k - 10]) / 1e-2);
  });
  EXPECT_LE(a_peak, 1.2 * 2.0);
  EXPECT_LE(a_mean_max, 1.05 * 2.0);
  EXPECT_GE(a_mean_max, 0.95 * 2.0);
  EXPECT_NEAR(rig.joint(), kHome_rad + 0.2, 1e-4);
}

TEST(Drive, TorqueLimitIsRespectedAndAnOverloadBacksTheJointOff) {
  DriveParams p = clean_drive();
  const double capacity_Nm = p.gear_ratio * p.max_motor_torque_Nm;  // 380 N m at the joint
  {
    DriveRig rig(p, -0.8 * capacity_Nm);
    rig.enable();
    rig.hold(1000 * kMs);
    EXPECT_NEAR(rig.joint(), kHome_rad, 1e-3);  // within capacity: holds
    EXPECT_FALSE(rig.drive.feedback().at_limit);
  }
  DriveRig rig(p, -1.3 * capacity_Nm);
  rig.enable();
  double torque_max = 0.0;
  bool flagged = false;
  rig.run(300 * kMs, {}, [&] {
    torque_max = std::max(torque_max, std::abs(rig.drive.feedback().torque_motor_Nm));
    flagged = flagged || rig.drive.feedback().at_limit;
  });
  EXPECT_LE(torque_max, p.max_motor_torque_Nm + 1e-12);
  EXPECT_DOUBLE_EQ(torque_max, p.max_motor_torque_Nm);
  EXPECT_TRUE(flagged);
  EXPECT_LT(rig.joint(), kHome_rad - 0.01);  // overpowered
}

TEST(Drive, HardStopHoldsTheJointAndIsReported) {
  DriveParams p = clean_drive();
  DriveRig rig(p);
  rig.enable();
  // Ramp the target well past the upper stop.
  rig.run(2000 * kMs, [&] { rig.send(std::min(rig.target + 0.004, p.max_joint_rad + 0.05)); });
  const double penetration_max = p.gear_ratio * p.max_motor_torque_Nm / p.stop_stiffness_Nm_rad;
  EXPECT_GT(rig.joint(), p.max_joint_rad);
  EXPECT_LT(rig.joint(), p.max_joint_rad + 1.05 * penetration_max);
  EXPECT_TRUE(rig.drive.feedback().at_hard_stop);
  EXPECT_TRUE(rig.drive.feedback().at_limit);
  EXPECT_EQ(rig.drive.truth().hard_stop, 1);
  const double pinned = rig.joint();
  rig.hold(500 * kMs);
  EXPECT_NEAR(rig.joint(), pinned, 1e-5);
  // Back off: free again.
  rig.run(1000 * kMs, [&] { rig.send(p.max_joint_rad - 0.05); });
  EXPECT_FALSE(rig.drive.feedback().at_hard_stop);
  EXPECT_EQ(rig.drive.truth().hard_stop, 0);
}

TEST(Drive, QuickStopDeceleratesAtItsRateThenHoldsAndReportsStandstill) {
  DriveParams p = clean_drive();
  DriveRig rig(p, -10.0);
  rig.enable();
  const double speed = 0.3;
  rig.run(1000 * kMs, [&] { rig.send(rig.target + speed * 0.01); });
  ASSERT_NEAR(rig.drive.feedback().velocity_joint_rad_s, speed, 0.01);
  EXPECT_FALSE(rig.drive.feedback().standstill);
  rig.send(rig.target, true, true);  // quick stop
  const double t0 = rig.time_s();
  double t_stop = -1.0, t_standstill = -1.0;
  rig.run(600 * kMs, {}, [&] {
    const DriveFeedback f = rig.drive.feedback();
    if (t_stop < 0 && std::abs(f.velocity_joint_rad_s) < p.standstill_velocity_rad_s) {
      t_stop = rig.time_s();
    }
    if (t_standstill < 0 && f.standstill) t_standstill = rig.time_s();
  });
  const double expected = speed / p.quick_stop_decel_rad_s2;  // 0.15 s
  EXPECT_NEAR(t_stop - t0, expected, 0.1 * expected);
  EXPECT_GE(t_standstill - t_stop, 0.9 * static_cast<double>(p.standstill_window_ns) * 1e-9);
  EXPECT_LT(t_standstill - t_stop, 0.05);
  const double held = rig.joint();
  rig.hold(500 * kMs);
  EXPECT_NEAR(rig.joint(), held, 1e-5);
  EXPECT_TRUE(rig.drive.feedback().standstill);
}

TEST(Drive, BrakeHoldsTheMotorWhenDisabled) {
  DriveParams p = clean_drive();
  p.backlash_arcmin = 4.0;
  const double b = 4.0 * kRadPerArcmin;
  DriveRig rig(p, -50.0);
  rig.hold(200 * kMs);  // disabled from the start: brake on
  EXPECT_TRUE(rig.drive.truth().brake_engaged);
  const double motor = rig.motor();
  const double joint = rig.joint();
  rig.drive.set_external_torque(50.0);  // the load reverses (e.g. a gust)
  rig.hold(500 * kMs);
  EXPECT_EQ(rig.motor(), motor);  // the brake does not slip
  // The joint moves only across the dead band and the twist: b + 100 N m / k.
  EXPECT_NEAR(rig.joint() - joint, b + 100.0 / p.stiffness_Nm_rad, 0.02 * b);
  // Beyond the brake's capacity (N x brake torque) the motor slips.
  rig.drive.set_external_torque(1.5 * p.gear_ratio * p.brake_torque_Nm);
  rig.hold(200 * kMs);
  EXPECT_GT(rig.motor(), motor + 0.01);
}

TEST(Drive, StallFaultCapsTheTorqueAndTheLoadWins) {
  DriveParams p = clean_drive();
  DriveRig rig(p, -50.0);
  rig.enable();
  rig.hold(300 * kMs);
  ASSERT_NEAR(rig.joint(), kHome_rad, 1e-3);
  DriveFaults stall;
  stall.stall = true;
  stall.stall_torque_Nm = 0.05;  // 5 N m at the joint against 50 N m of load
  rig.drive.set_faults(stall);
  double torque_max = 0.0;
  rig.run(500 * kMs, {}, [&] {
    torque_max = std::max(torque_max, std::abs(rig.drive.feedback().torque_motor_Nm));
  });
  EXPECT_LE(torque_max, 0.05 + 1e-12);
  EXPECT_LT(rig.joint(), kHome_rad - 0.05);  // sagging under the load
  EXPECT_TRUE(rig.drive.feedback().at_limit);
}

TEST(Drive, JammedJointStaysPutWhileTheMotorWindsUpTheGear) {
  DriveParams p = clean_drive();
  p.backlash_arcmin = 3.0;
  DriveRig rig(p);
  rig.enable();
  rig.hold(100 * kMs);
  DriveFaults jam;
  jam.jammed = true;
  rig.drive.set_faults(jam);
  const double joint = rig.joint();
  rig.run(1000 * kMs, [&] { rig.send(rig.target + 0.001); });
  EXPECT_EQ(rig.joint(), joint);
  const DriveFeedback f = rig.drive.feedback();
  EXPECT_GT(f.following_error_rad, 0.05);
  EXPECT_NEAR(std::abs(f.torque_motor_Nm), p.max_motor_torque_Nm, 1e-9);
  const double wind_up =
      p.gear_ratio * p.max_motor_torque_Nm / p.stiffness_Nm_rad + 1.5 * kRadPerArcmin;
  EXPECT_NEAR(rig.motor() - joint, wind_up, 0.05 * wind_up);
}

TEST(Drive, AddedFollowingErrorFaultMakesTheLoopSettleBehind) {
  DriveRig rig(DriveParams{}, -10.0);
  rig.enable();
  const double demand = rig.target;
  DriveFaults f;
  f.added_following_error_rad = 0.002;
  rig.drive.set_faults(f);
  rig.hold(1000 * kMs);
  EXPECT_NEAR(rig.drive.feedback().following_error_rad, 0.002, 2e-5);
  EXPECT_NEAR(rig.drive.feedback().position_joint_rad, demand - 0.002, 2e-5);
}

TEST(Drive, ReportsTheMotorEncoderDividedByTheRatioNotTheJoint) {
  MotorEncoderParams enc;
  enc.counts_per_rev = 1u << 17;
  enc.zero_offset_motor_rad = 0.5;  // 5 mrad at the joint
  DriveParams p = clean_drive();
  DriveRig rig(p, -20.0, enc);
  rig.enable();
  rig.hold(500 * kMs);
  const DriveFeedback f = rig.drive.feedback();
  const double lsb_joint = 2.0 * test::kPi / enc.counts_per_rev / p.gear_ratio;
  // Quantised in motor counts ...
  EXPECT_NEAR(f.position_joint_rad / lsb_joint, std::round(f.position_joint_rad / lsb_joint), 1e-6);
  EXPECT_EQ(static_cast<double>(f.motor_counts) * lsb_joint, f.position_joint_rad);
  // ... of the motor angle plus the encoder offset, not of the joint: the load (-20 N m) twists
  // the gear so that the motor leads the joint by 20 N m / k.
  EXPECT_NEAR(f.position_joint_rad, rig.motor() + 0.005, lsb_joint);
  EXPECT_NEAR(f.position_joint_rad - rig.joint(), 0.005 + 20.0 / p.stiffness_Nm_rad, 2 * lsb_joint);
  EXPECT_NEAR(rig.joint(), kHome_rad, 1e-5);  // held where it was enabled
}

TEST(Drive, EnablingDoesNotJump) {
  DriveRig rig(DriveParams{}, -15.0);
  rig.hold(100 * kMs);
  const double before = rig.joint();
  rig.enable();
  double worst = 0.0;
  rig.run(1000 * kMs, {}, [&] { worst = std::max(worst, std::abs(rig.joint() - before)); });
  EXPECT_LT(worst, 2e-4);
}

TEST(Drive, RejectsASubstepTooLongForTheStiffestMode) {
  DriveParams p;
  p.stop_stiffness_Nm_rad = 1e9;
  try {
    ServoDrive d(p, {}, test::kLoadInertia_kg_m2, kHome_rad, kMs, 4);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("raise substeps"), std::string::npos) << ex.what();
  }
  DriveParams bad;
  bad.stiffness_Nm_rad = 0.0;  // rigid with backlash
  EXPECT_THROW(ServoDrive(bad, {}, 1.0, 0.5, kMs, 4), std::invalid_argument);
  EXPECT_THROW(ServoDrive(DriveParams{}, {}, 1.0, 0.5, kMs, 3), std::invalid_argument);
}

TEST(Drive, StepsWithoutAllocating) {
  DriveRig rig(DriveParams{}, -10.0);
  rig.enable();
  DriveFaults f;
  f.added_following_error_rad = 1e-4;
  const long before = zenith::testing::allocation_count();
  rig.run(200 * kMs, [&] { rig.send(rig.target + 1e-4); });
  rig.drive.set_faults(f);
  rig.send(rig.target, true, true);
  rig.hold(100 * kMs);
  EXPECT_EQ(zenith::testing::allocation_count(), before);
}

}  // namespace
}  // namespace zenith::plant
