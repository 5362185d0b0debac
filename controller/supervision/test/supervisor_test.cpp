#include "controller/supervision/supervisor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "tools/testing/allocation_counter.hpp"

namespace zenith::ctl {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr std::int64_t kCycleNs = 10'000'000;

SupervisionInputs healthy(std::int64_t cycle = 0) {
  SupervisionInputs in;
  in.t_ns = cycle * kCycleNs;
  in.encoder_frame = {true, true, true};
  in.drive = {DriveHealth::kHealthy, DriveHealth::kHealthy, DriveHealth::kHealthy};
  in.target_rad = {0.1, 0.2, 0.3};
  return in;
}

struct Rig {
  Supervisor sup;
  std::int64_t cycle = 0;
  explicit Rig(const SupervisionConfig& c = {}) : sup(c) {}
  Reaction run(SupervisionInputs in, int cycles = 1) {
    Reaction r = Reaction::kNone;
    for (int i = 0; i < cycles; ++i) {
      in.t_ns = ++cycle * kCycleNs;
      r = sup.step(in);
    }
    return r;
  }
};

TEST(Supervisor, HealthyInputsRaiseNothingAndPassTargetsThrough) {
  Rig rig;
  EXPECT_EQ(rig.run(healthy(), 100), Reaction::kNone);
  EXPECT_EQ(rig.sup.active_faults(), 0u);
  EXPECT_EQ(rig.sup.commanded_targets()[2], 0.3);
  EXPECT_EQ(rig.sup.fault_reset(), ResetOutcome::kAccepted);
}

TEST(Supervisor, EncoderMissingHoldsThenQuickStops) {
  Rig rig;  // N = 3, M = 5
  rig.run(healthy(), 5);
  auto in = healthy();
  in.encoder_frame[1] = false;
  in.target_rad = {9.0, 9.0, 9.0};  // what a control law fed by stale data might produce
  EXPECT_EQ(rig.run(in, 2), Reaction::kNone);
  EXPECT_EQ(rig.run(in), Reaction::kHold);
  EXPECT_TRUE(rig.sup.active(FaultCode::kEncoderFramesMissing));
  EXPECT_EQ(rig.sup.record(FaultCode::kEncoderFramesMissing).first_cycle, 8);
  EXPECT_EQ(rig.sup.record(FaultCode::kEncoderFramesMissing).first_t_ns, 8 * kCycleNs);
  EXPECT_EQ(rig.sup.record(FaultCode::kEncoderFramesMissing).sources, 0b010);
  EXPECT_EQ(rig.sup.commanded_targets()[0], 0.1);  // frozen at the last valid targets
  EXPECT_EQ(rig.run(in, 4), Reaction::kHold);
  EXPECT_EQ(rig.run(in), Reaction::kQuickStop);
  EXPECT_TRUE(rig.sup.active(FaultCode::kEncoderLost));
  EXPECT_EQ(rig.sup.record(FaultCode::kEncoderLost).first_cycle, 13);
}

TEST(Supervisor, EncoderGapShorterThanNIsIgnored) {
  Rig rig;
  auto in = healthy();
  in.encoder_frame[0] = false;
  for (int i = 0; i < 10; ++i) {
    rig.run(in, 2);
    rig.run(healthy());
  }
  EXPECT_EQ(rig.sup.reaction(), Reaction::kNone);
}

TEST(Supervisor, HeartbeatLossQuickStops) {
  Rig rig;
  auto in = healthy();
  in.heartbeat_lost[4] = true;
  EXPECT_EQ(rig.run(in), Reaction::kQuickStop);
  EXPECT_EQ(rig.sup.record(FaultCode::kHeartbeatLost).sources, 0b10000);
}

TEST(Supervisor, DriveFaultAndEmcyDisable) {
  Rig rig;
  auto in = healthy();
  in.drive[2] = DriveHealth::kFault;
  EXPECT_EQ(rig.run(in), Reaction::kDisable);
  EXPECT_TRUE(rig.sup.active(FaultCode::kDriveFault));
  Rig rig2;
  in = healthy();
  in.emcy_error_code[3] = 0x7300;
  EXPECT_EQ(rig2.run(in), Reaction::kDisable);
  EXPECT_TRUE(rig2.sup.active(FaultCode::kEmcyError));
}

TEST(Supervisor, BetaAlphaInconsistencyIsDebounced) {
  Rig rig;  // 0.5 deg, 3 cycles
  auto in = healthy();
  in.beta_alpha_angle_rad = 0.6 * kDeg;
  rig.run(in, 2);
  rig.run(healthy());  // a single good cycle restarts the debounce
  EXPECT_EQ(rig.run(in, 2), Reaction::kNone);
  in.beta_alpha_angle_rad =
      std::numeric_limits<double>::quiet_NaN();  // neither advances nor restarts
  EXPECT_EQ(rig.run(in, 5), Reaction::kNone);
  in.beta_alpha_angle_rad = -0.6 * kDeg;
  EXPECT_EQ(rig.run(in), Reaction::kQuickStop);
  EXPECT_TRUE(rig.sup.active(FaultCode::kBetaAlphaInconsistent));
  in.beta_alpha_angle_rad = 0.4 * kDeg;
  Rig rig2;
  EXPECT_EQ(rig2.run(in, 50), Reaction::kNone);
}

TEST(Supervisor, FollowingErrorQuickStops) {
  Rig rig;  // 0.02 rad, 2 cycles
  auto in = healthy();
  in.following_error_rad[0] = -0.03;
  EXPECT_EQ(rig.run(in), Reaction::kNone);
  EXPECT_EQ(rig.run(in), Reaction::kQuickStop);
  EXPECT_EQ(rig.sup.record(FaultCode::kFollowingError).sources, 0b001);
  Rig rig2;
  in = healthy();
  in.following_error_rad[1] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(rig2.run(in, 2), Reaction::kQuickStop);
}

TEST(Supervisor, CommandHeldByLimitsForMoreThanKCyclesHolds) {
  SupervisionConfig config;
  config.command_limited_cycles = 10;
  Rig rig(config);
  auto in = healthy();
  in.target_held_by_limits = true;
  EXPECT_EQ(rig.run(in, 10), Reaction::kNone);
  EXPECT_EQ(rig.run(in), Reaction::kHold);
  EXPECT_TRUE(rig.sup.active(FaultCode::kCommandLimited));
}

TEST(Supervisor, MostSevereReactionWinsAndFaultsLatch) {
  Rig rig;
  auto in = healthy();
  in.encoder_frame[0] = false;
  EXPECT_EQ(rig.run(in, 3), Reaction::kHold);
  in.heartbeat_lost[0] = true;
  EXPECT_EQ(rig.run(in), Reaction::kQuickStop);
  in.drive[0] = DriveHealth::kFault;
  EXPECT_EQ(rig.run(in), Reaction::kDisable);
  EXPECT_EQ(rig.run(healthy(), 20), Reaction::kDisable);  // latched
  const auto names = rig.sup.active_fault_names();
  ASSERT_EQ(names.count, 3);
  EXPECT_EQ(names.names[0], "encoder_frames_missing");
  EXPECT_EQ(names.names[1], "heartbeat_lost");
  EXPECT_EQ(names.names[2], "drive_fault");
  EXPECT_EQ(rig.sup.active_faults(), fault_bit(FaultCode::kEncoderFramesMissing) |
                                         fault_bit(FaultCode::kHeartbeatLost) |
                                         fault_bit(FaultCode::kDriveFault));
  EXPECT_EQ(rig.sup.record(FaultCode::kHeartbeatLost).first_cycle, 4);  // not re-stamped
}

TEST(Supervisor, ResetIsRefusedUntilTheStateIsKnown) {
  Rig rig;
  EXPECT_EQ(rig.sup.fault_reset(), ResetOutcome::kNoInputs);
  auto in = healthy();
  in.drive[1] = DriveHealth::kFault;
  in.emcy_error_code[1] = 0x2310;
  rig.run(in);
  EXPECT_EQ(rig.sup.fault_reset(), ResetOutcome::kDriveFault);
  in.drive[1] = DriveHealth::kUnknown;
  rig.run(in);
  EXPECT_EQ(rig.sup.fault_reset(), ResetOutcome::kDriveStateUnknown);
  in.drive[1] = DriveHealth::kHealthy;
  rig.run(in);
  EXPECT_EQ(rig.sup.fault_reset(), ResetOutcome::kEmcyActive);
  EXPECT_EQ(rig.sup.reaction(), Reaction::kDisable);
  in.emcy_error_code[1] = 0;
  in.beta_alpha_angle_rad = std::nan("");
  rig.run(in);
  EXPECT_EQ(rig.sup.fault_reset(), ResetOutcome::kBetaAlphaUnknown);
  in.beta_alpha_angle_rad = 1.0 * kDeg;
  rig.run(in);
  EXPECT_EQ(rig.sup.fault_reset(), ResetOutcome::kBetaAlphaInconsistent);
  in = healthy();
  in.following_error_rad[2] = 0.5;
  rig.run(in);
  EXPECT_EQ(rig.sup.fault_reset(), ResetOutcome::kFollowingError);
  in = healthy();
  in.encoder_frame[2] = false;
  rig.run(in);
  EXPECT_EQ(rig.sup.fault_reset(), ResetOutcome::kEncoderMissing);
  in = healthy();
  in.heartbeat_lost[5] = true;
  rig.run(in);
  EXPECT_EQ(rig.sup.fault_reset(), ResetOutcome::kHeartbeatLost);
  in = healthy();
  in.target_held_by_limits = true;
  rig.run(in);
  EXPECT_EQ(rig.sup.fault_reset(), ResetOutcome::kTargetHeldByLimits);
  EXPECT_NE(rig.sup.active_faults(), 0u);

  rig.run(healthy());
  EXPECT_EQ(rig.sup.fault_reset(), ResetOutcome::kAccepted);
  EXPECT_EQ(rig.sup.active_faults(), 0u);
  EXPECT_EQ(rig.sup.reaction(), Reaction::kNone);
  EXPECT_EQ(rig.sup.record(FaultCode::kDriveFault).first_cycle, -1);
  EXPECT_EQ(rig.run(healthy(), 10), Reaction::kNone);
}

TEST(Supervisor, NamesAndReactionsAreDefinedForEveryCode) {
  for (int i = 0; i < kFaultCount; ++i) {
    const auto code = static_cast<FaultCode>(i);
    EXPECT_NE(to_string(code), "unknown");
    EXPECT_NE(reaction_of(code), Reaction::kNone);
  }
  EXPECT_EQ(reaction_of(FaultCode::kEncoderFramesMissing), Reaction::kHold);
  EXPECT_EQ(reaction_of(FaultCode::kCommandLimited), Reaction::kHold);
  EXPECT_EQ(reaction_of(FaultCode::kEmcyError), Reaction::kDisable);
  EXPECT_EQ(to_string(Reaction::kQuickStop), "quick_stop");
  EXPECT_EQ(to_string(ResetOutcome::kAccepted), "accepted");
  EXPECT_LT(Reaction::kNone, Reaction::kHold);
  EXPECT_LT(Reaction::kHold, Reaction::kQuickStop);
  EXPECT_LT(Reaction::kQuickStop, Reaction::kDisable);
}

TEST(Supervisor, BadConfigThrows) {
  SupervisionConfig config;
  EXPECT_TRUE(check(config).empty());
  config.encoder_missing_hold_cycles = 0;
  EXPECT_THROW(Supervisor{config}, std::invalid_argument);
  config = {};
  config.beta_alpha_threshold_rad = std::nan("");
  EXPECT_FALSE(check(config).empty());
}

// The ranges are those a file is held to (supervision_params.cpp), not weaker ones.
TEST(Supervisor, ConfigRangesAreTheFilesRanges) {
  SupervisionConfig config;
  config.beta_alpha_threshold_rad = 200.0 * (std::numbers::pi / 180.0);
  EXPECT_EQ(check(config), "beta_alpha_threshold_deg: expected a number in (0, 180], got 200");
  config = {};
  config.command_limited_cycles = 2'000'000;
  EXPECT_EQ(check(config),
            "command_limited_cycles: expected a number in [0, 1000000], got 2000000");
  EXPECT_THROW(Supervisor{config}, std::invalid_argument);
}

TEST(Supervisor, CycleAndResetNeitherAllocateNorThrow) {
  Rig rig;
  static_assert(noexcept(rig.sup.step(SupervisionInputs{})));
  static_assert(noexcept(rig.sup.fault_reset()));
  auto bad = healthy();
  bad.encoder_frame[0] = false;
  bad.heartbeat_lost[1] = true;
  bad.drive[2] = DriveHealth::kFault;
  bad.emcy_error_code[3] = 0x8250;
  bad.beta_alpha_angle_rad = 1.0;
  bad.following_error_rad[1] = 1.0;
  bad.target_held_by_limits = true;
  const long before = testing::allocation_count();
  for (int i = 0; i < 200; ++i) rig.run(i % 50 < 25 ? bad : healthy());
  (void)rig.sup.fault_reset();
  (void)rig.sup.active_fault_names();
  EXPECT_EQ(testing::allocation_count(), before);
}

}  // namespace
}  // namespace zenith::ctl
