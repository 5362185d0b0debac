// CiA 402 drive over the bus: the state machine seen in the statusword, driven by RPDO and SDO;
// faults, fault reset, quick stop options, leaving operational.
#include <gtest/gtest.h>

#include "plant/canopen/test/drive_test_bench.hpp"

namespace zenith::plant::canopen {
namespace {

using can::NmtCommand;
using testing::DriveBench;
using testing::is_download_ok;
using testing::is_upload;
using testing::kMs;

constexpr std::uint16_t kRemote = kSwRemote;

TEST(DriveState, BootsIntoSwitchOnDisabled) {
  DriveBench b;
  EXPECT_EQ(b.drive.drive_state(), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(b.drive.statusword(), 0x0240);
  EXPECT_TRUE(is_upload(b.master.read(0x6041, 0, kMs), 0x0240, 2));
  EXPECT_TRUE(is_upload(b.master.read(0x6061, 0, kMs), 8, 1));
  EXPECT_FALSE(b.drive.demand().power_stage_enabled);
}

TEST(DriveState, EnableSequenceByRpdoShowsInTheTpdo) {
  DriveBench b;
  b.master.start(0);
  struct Step {
    std::uint16_t controlword;
    DriveState state;
    std::uint16_t statusword;
  };
  const Step steps[] = {
      {kCwShutdown, DriveState::kReadyToSwitchOn, 0x0231},
      {kCwSwitchOnCmd, DriveState::kSwitchedOn, 0x0233},
      {kCwEnableOperationCmd, DriveState::kOperationEnabled, 0x1237},
      {kCwSwitchOnCmd, DriveState::kSwitchedOn, 0x0233},  // disable operation
      {kCwEnableOperationCmd, DriveState::kOperationEnabled, 0x1237},
      {kCwShutdown, DriveState::kReadyToSwitchOn, 0x0231},
      {kCwEnableOperationCmd, DriveState::kOperationEnabled, 0x1237},  // 3 + 4 at once
      {kCwDisableVoltage, DriveState::kSwitchOnDisabled, 0x0240},
  };
  std::int64_t t = 10 * kMs;
  for (const Step& s : steps) {
    b.master.rpdo(s.controlword, 0, t - 5 * kMs);
    EXPECT_EQ(b.drive.drive_state(), s.state) << to_string(b.drive.drive_state());
    b.master.sync(t);
    ASSERT_TRUE(b.tpdo_statusword().has_value());
    EXPECT_EQ(*b.tpdo_statusword(), s.statusword) << std::hex << s.controlword;
    EXPECT_EQ(b.drive.demand().power_stage_enabled, s.state == DriveState::kOperationEnabled);
    t += 10 * kMs;
  }
}

TEST(DriveState, ControlwordBySdoWorksInPreOperational) {
  DriveBench b;
  ASSERT_TRUE(is_download_ok(b.master.write(0x6040, 0, kCwShutdown, 2, 1 * kMs)));
  ASSERT_TRUE(is_download_ok(b.master.write(0x6040, 0, kCwSwitchOnCmd, 2, 2 * kMs)));
  ASSERT_TRUE(is_download_ok(b.master.write(0x6040, 0, kCwEnableOperationCmd, 2, 3 * kMs)));
  EXPECT_EQ(b.drive.drive_state(), DriveState::kOperationEnabled);
  EXPECT_TRUE(is_upload(b.master.read(0x6040, 0, 4 * kMs), kCwEnableOperationCmd, 2));
  EXPECT_TRUE(is_upload(b.master.read(0x6041, 0, 4 * kMs), 0x1237, 2));
  b.master.sync(10 * kMs);
  EXPECT_FALSE(b.tpdo_statusword().has_value());  // no PDOs in pre-operational
}

TEST(DriveState, RpdoIsIgnoredOutsideOperational) {
  DriveBench b;
  b.master.rpdo(kCwShutdown, 0, 1 * kMs);
  EXPECT_EQ(b.drive.drive_state(), DriveState::kSwitchOnDisabled);
  b.master.start(2 * kMs);
  b.master.nmt(NmtCommand::kStop, 3 * kMs);
  b.master.rpdo(kCwShutdown, 0, 4 * kMs);
  EXPECT_EQ(b.drive.drive_state(), DriveState::kSwitchOnDisabled);
  b.master.start(5 * kMs);
  b.master.rpdo(kCwShutdown, 0, 6 * kMs);
  EXPECT_EQ(b.drive.drive_state(), DriveState::kReadyToSwitchOn);
}

TEST(DriveState, QuickStopOption2DeceleratesThenSwitchesOnDisabled) {
  DriveBench b;
  b.start_and_enable(0);
  b.feedback(100);
  b.master.rpdo(kCwQuickStopCmd, 0, 5 * kMs);
  EXPECT_EQ(b.drive.drive_state(), DriveState::kQuickStopActive);
  EXPECT_TRUE(b.drive.demand().power_stage_enabled);
  EXPECT_TRUE(b.drive.demand().quick_stop_active);
  EXPECT_FALSE(b.drive.demand().fault_reaction_active);
  b.master.sync(10 * kMs);
  EXPECT_EQ(b.tpdo_statusword(), std::optional<std::uint16_t>(0x0217));  // bit 5 low
  b.feedback(120, 0, true);  // the physics reports standstill
  EXPECT_EQ(b.drive.drive_state(), DriveState::kSwitchOnDisabled);
  EXPECT_FALSE(b.drive.demand().power_stage_enabled);
  EXPECT_FALSE(b.drive.demand().quick_stop_active);
}

TEST(DriveState, QuickStopOption6HoldsAndCanBeReenabled) {
  DriveBench b;
  ASSERT_TRUE(is_download_ok(b.master.write(0x605A, 0, 6, 2, 0)));
  EXPECT_EQ(b.drive.demand().quick_stop_option_code, 6);
  b.start_and_enable(1 * kMs);
  b.master.rpdo(kCwQuickStopCmd, 0, 5 * kMs);
  b.feedback(777, 0, true);
  EXPECT_EQ(b.drive.drive_state(), DriveState::kQuickStopActive);
  EXPECT_TRUE(b.drive.demand().power_stage_enabled);  // holding
  EXPECT_EQ(b.drive.statusword() & kSwStateMask, 0x0007);
  b.master.rpdo(kCwEnableOperationCmd, 5000, 8 * kMs);  // transition 16
  EXPECT_EQ(b.drive.drive_state(), DriveState::kOperationEnabled);
  EXPECT_EQ(b.drive.demand().csp_target_pu, 777);  // holds where it stopped
}

TEST(DriveState, QuickStopThenDisableVoltage) {
  DriveBench b;
  ASSERT_TRUE(is_download_ok(b.master.write(0x605A, 0, 6, 2, 0)));
  b.start_and_enable(1 * kMs);
  b.master.rpdo(kCwQuickStopCmd, 0, 5 * kMs);
  b.master.rpdo(kCwDisableVoltage, 0, 6 * kMs);
  EXPECT_EQ(b.drive.drive_state(), DriveState::kSwitchOnDisabled);
}

TEST(DriveFault, InjectedFaultReactsThenFaultsWithEmcy) {
  DriveBench b;
  b.start_and_enable(0);
  b.master.out.clear();
  b.drive.inject_fault(0x2310, 5 * kMs, b.master.out, {1, 2, 3, 4, 5});
  EXPECT_EQ(b.drive.drive_state(), DriveState::kFaultReactionActive);
  EXPECT_TRUE(b.drive.demand().fault_reaction_active);
  EXPECT_TRUE(b.drive.demand().quick_stop_active);
  const auto emcys = b.master.emcys();
  ASSERT_EQ(emcys.size(), 1u);
  EXPECT_EQ(emcys[0].error_code, 0x2310);
  EXPECT_EQ(emcys[0].error_register, 0x03);  // generic + current
  EXPECT_EQ(emcys[0].manufacturer_data, (std::array<std::uint8_t, 5>{1, 2, 3, 4, 5}));
  EXPECT_EQ(b.master.out[0].due_ns, 5 * kMs);
  EXPECT_TRUE(is_upload(b.master.read(0x1001, 0, 6 * kMs), 0x03, 1));
  b.master.sync(10 * kMs);
  EXPECT_EQ(b.tpdo_statusword(), std::optional<std::uint16_t>(0x021F));
  b.feedback(0, 0, true);
  EXPECT_EQ(b.drive.drive_state(), DriveState::kFault);
  EXPECT_FALSE(b.drive.demand().power_stage_enabled);
  b.master.sync(20 * kMs);
  EXPECT_EQ(b.tpdo_statusword(), std::optional<std::uint16_t>(0x0208));
  // Commands do nothing in fault; the fault reset edge does.
  b.master.rpdo(kCwEnableOperationCmd, 0, 21 * kMs);
  EXPECT_EQ(b.drive.drive_state(), DriveState::kFault);
  b.master.rpdo(kCwFaultResetCmd, 0, 22 * kMs);
  EXPECT_EQ(b.drive.drive_state(), DriveState::kSwitchOnDisabled);
  const auto reset = b.master.emcys();
  ASSERT_EQ(reset.size(), 1u);
  EXPECT_EQ(reset[0].error_code, 0x0000);
  EXPECT_EQ(reset[0].error_register, 0x00);
  EXPECT_EQ(b.drive.error_register(), 0);
}

TEST(DriveFault, FaultWithThePowerStageOffIsImmediateAndResetClearsAllErrors) {
  DriveBench b;
  b.master.start(0);
  b.master.out.clear();
  b.drive.inject_fault(0x7121, 1 * kMs, b.master.out);
  EXPECT_EQ(b.drive.drive_state(), DriveState::kFault);
  b.master.out.clear();
  b.drive.inject_fault(0x4310, 2 * kMs, b.master.out);  // a second error: a second EMCY
  ASSERT_EQ(b.master.emcys().size(), 1u);
  EXPECT_EQ(b.master.emcys()[0].error_code, 0x4310);
  EXPECT_EQ(b.master.emcys()[0].error_register, 0x09);
  b.master.out.clear();
  b.drive.inject_fault(0x4310, 3 * kMs, b.master.out);  // already active: no repeat
  EXPECT_TRUE(b.master.emcys().empty());
  b.master.rpdo(kCwFaultResetCmd, 0, 4 * kMs);
  ASSERT_EQ(b.master.emcys().size(), 1u);  // one error reset for both
  EXPECT_EQ(b.master.emcys()[0].error_code, 0x0000);
  EXPECT_EQ(b.drive.errors().active_count(), 0u);
}

TEST(DriveFault, FaultResetNeedsARisingEdgeOfBit7) {
  DriveBench b;
  b.master.start(0);
  b.master.rpdo(kCwFaultResetCmd, 0, 1 * kMs);  // bit 7 high before the fault
  b.master.out.clear();
  b.drive.inject_fault(0x7121, 2 * kMs, b.master.out);
  b.master.rpdo(kCwFaultResetCmd, 0, 3 * kMs);
  EXPECT_EQ(b.drive.drive_state(), DriveState::kFault);
  b.master.rpdo(0x0000, 0, 4 * kMs);
  b.master.rpdo(kCwFaultResetCmd, 0, 5 * kMs);
  EXPECT_EQ(b.drive.drive_state(), DriveState::kSwitchOnDisabled);
  // From there the usual sequence enables again (bit 7 back low first).
  b.master.rpdo(kCwShutdown, 0, 6 * kMs);
  b.master.rpdo(kCwEnableOperationCmd, 0, 7 * kMs);
  EXPECT_EQ(b.drive.drive_state(), DriveState::kOperationEnabled);
}

TEST(DriveFault, FaultReactionOption0GoesStraightToFault) {
  DriveConfig config;
  config.fault_reaction_option_code = 0;
  DriveBench b(config);
  b.start_and_enable(0);
  b.master.out.clear();
  b.drive.inject_fault(0x2310, 5 * kMs, b.master.out);
  EXPECT_EQ(b.drive.drive_state(), DriveState::kFault);
  EXPECT_FALSE(b.drive.demand().power_stage_enabled);
}

TEST(DriveNmt, LeavingOperationalAppliesTheAbortConnectionOption) {
  {
    DriveBench b;  // default 1: fault
    b.start_and_enable(0);
    b.master.nmt(NmtCommand::kEnterPreOperational, 5 * kMs);
    EXPECT_EQ(b.drive.drive_state(), DriveState::kFaultReactionActive);
    ASSERT_EQ(b.master.emcys().size(), 1u);
    EXPECT_EQ(b.master.emcys()[0].error_code, kEmcyCommunication);
    EXPECT_EQ(b.master.emcys()[0].error_register, 0x11);
  }
  {
    DriveConfig config;
    config.abort_connection_option_code = 3;
    DriveBench b(config);
    b.start_and_enable(0);
    b.master.nmt(NmtCommand::kStop, 5 * kMs);
    EXPECT_EQ(b.drive.drive_state(), DriveState::kQuickStopActive);
    EXPECT_TRUE(b.master.out.empty());  // no EMCY, and none allowed in stopped anyway
  }
  {
    DriveConfig config;
    config.abort_connection_option_code = 2;
    DriveBench b(config);
    b.start_and_enable(0);
    b.master.nmt(NmtCommand::kEnterPreOperational, 5 * kMs);
    EXPECT_EQ(b.drive.drive_state(), DriveState::kSwitchOnDisabled);
  }
  {
    DriveConfig config;
    config.abort_connection_option_code = 0;
    DriveBench b(config);
    b.start_and_enable(0);
    b.master.nmt(NmtCommand::kEnterPreOperational, 5 * kMs);
    EXPECT_EQ(b.drive.drive_state(), DriveState::kOperationEnabled);
  }
}

TEST(DriveNmt, ResetCommunicationSendsBootUpBeforeTheEmcy) {
  DriveBench b;
  b.start_and_enable(0);
  b.master.nmt(NmtCommand::kResetCommunication, 5 * kMs);
  ASSERT_EQ(b.master.out.size(), 2u);
  EXPECT_EQ(b.master.out[0].frame.id, 0x701u);
  EXPECT_EQ(b.master.out[1].frame.id, 0x081u);
  EXPECT_EQ(b.drive.drive_state(), DriveState::kFaultReactionActive);
}

TEST(DriveNmt, ResetNodeResetsTheDevice) {
  DriveBench b;
  ASSERT_TRUE(is_download_ok(b.master.write(0x605A, 0, 6, 2, 0)));
  b.start_and_enable(1 * kMs);
  b.drive.inject_fault(0x7121, 5 * kMs, b.master.out);
  b.master.nmt(NmtCommand::kResetNode, 6 * kMs);
  ASSERT_EQ(b.master.out.size(), 1u);  // the boot-up only
  EXPECT_EQ(b.drive.drive_state(), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(b.drive.error_register(), 0);
  EXPECT_FALSE(b.drive.demand().power_stage_enabled);
  EXPECT_TRUE(is_upload(b.master.read(0x605A, 0, 7 * kMs), 2, 2));
}

TEST(DriveNmt, PowerOffDropsThePowerStage) {
  DriveBench b;
  b.start_and_enable(0);
  b.drive.power_off();
  EXPECT_EQ(b.drive.drive_state(), DriveState::kNotReadyToSwitchOn);
  EXPECT_FALSE(b.drive.demand().power_stage_enabled);
  EXPECT_EQ(b.drive.statusword() & kSwStateMask, 0);
}

TEST(DriveStatusword, HaltLimitAndWarningBits) {
  DriveBench b;
  b.start_and_enable(0);
  b.feedback(0, 0, false);
  EXPECT_EQ(b.drive.statusword(), 0x1237);
  b.master.rpdo(kCwEnableOperationCmd | kCwHalt, 0, 5 * kMs);
  EXPECT_TRUE(b.drive.demand().halt);
  EXPECT_EQ(b.drive.statusword(), 0x0237);  // no longer follows the command
  b.feedback(0, 0, true);
  EXPECT_EQ(b.drive.statusword(), 0x0637);  // halted and still: target reached
  DriveFeedback f = b.drive.feedback();
  f.internal_limit = true;
  b.drive.set_feedback(f);
  b.drive.set_warning(true);
  EXPECT_EQ(b.drive.statusword(), 0x0637 | kSwInternalLimitActive | kSwWarning);
  b.master.rpdo(kCwEnableOperationCmd, 0, 6 * kMs);
  EXPECT_FALSE(b.drive.demand().halt);
  EXPECT_EQ(b.drive.statusword() & (kSwCspFollowsCommand | kSwTargetReached | kRemote),
            kSwCspFollowsCommand | kSwTargetReached | kRemote);
}

TEST(DriveConfigTest, RejectsOptionCodesOutOfRange) {
  DriveConfig config;
  config.quick_stop_option_code = 9;
  EXPECT_THROW(DriveNode{config}, std::invalid_argument);
  config = {};
  config.fault_reaction_option_code = -1;
  EXPECT_THROW(DriveNode{config}, std::invalid_argument);
}

}  // namespace
}  // namespace zenith::plant::canopen
