// CiA 402 drive in CSP: targets latched at SYNC, TPDOs on SYNC, RPDO timeout, following error,
// RPDO length errors.
#include <gtest/gtest.h>

#include "plant/canopen/test/drive_test_bench.hpp"

namespace zenith::plant::canopen {
namespace {

using testing::DriveBench;
using testing::is_download_ok;
using testing::is_upload;
using testing::kMs;

TEST(DriveCsp, TargetTakesEffectAtTheNextSync) {
  DriveBench b;
  b.feedback(1000);
  b.start_and_enable(0, 1000);
  EXPECT_EQ(b.drive.demand().csp_target_pu, 1000);  // enabling holds the position actual
  EXPECT_EQ(b.drive.demand().latched_target_count, 0u);
  b.master.rpdo(kCwEnableOperationCmd, 5000, 12 * kMs);
  EXPECT_EQ(b.drive.demand().csp_target_pu, 1000);  // not before the SYNC
  EXPECT_TRUE(is_upload(b.master.read(0x607A, 0, 13 * kMs), 5000, 4));
  b.master.sync(20 * kMs);
  EXPECT_EQ(b.drive.demand().csp_target_pu, 5000);
  EXPECT_EQ(b.drive.demand().target_latched_ns, 20 * kMs);
  EXPECT_EQ(b.drive.demand().latched_target_count, 1u);
  // The last target before a SYNC wins; a SYNC without a new target latches nothing.
  b.master.rpdo(kCwEnableOperationCmd, 6000, 25 * kMs);
  b.master.rpdo(kCwEnableOperationCmd, -7000, 27 * kMs);
  b.master.sync(30 * kMs);
  EXPECT_EQ(b.drive.demand().csp_target_pu, -7000);
  EXPECT_EQ(b.drive.demand().latched_target_count, 2u);
  b.master.sync(40 * kMs);
  EXPECT_EQ(b.drive.demand().target_latched_ns, 30 * kMs);
  EXPECT_EQ(b.drive.demand().latched_target_count, 2u);
}

TEST(DriveCsp, TargetSentWithTheEnableCommandIsLatchedToo) {
  DriveBench b;
  b.feedback(10);
  b.master.start(0);
  b.master.rpdo(kCwShutdown, 10, 1 * kMs);
  b.master.rpdo(kCwSwitchOnCmd, 10, 2 * kMs);
  b.master.rpdo(kCwEnableOperationCmd, 25, 3 * kMs);
  EXPECT_EQ(b.drive.demand().csp_target_pu, 10);
  b.master.sync(10 * kMs);
  EXPECT_EQ(b.drive.demand().csp_target_pu, 25);
}

TEST(DriveCsp, TargetsAreNotLatchedUnlessOperationEnabled) {
  DriveBench b;
  b.master.start(0);
  b.master.rpdo(kCwShutdown, 900, 1 * kMs);
  b.master.sync(10 * kMs);
  EXPECT_EQ(b.drive.demand().latched_target_count, 0u);
  // By SDO, the target waits for the SYNC as well.
  b.start_and_enable(11 * kMs, 0);
  ASSERT_TRUE(is_download_ok(b.master.write(0x607A, 0, 4321, 4, 15 * kMs)));
  EXPECT_NE(b.drive.demand().csp_target_pu, 4321);
  b.master.sync(20 * kMs);
  EXPECT_EQ(b.drive.demand().csp_target_pu, 4321);
}

TEST(DriveCsp, TpdosGoOutOnEverySyncWithTheLastFeedback) {
  DriveBench b;
  b.start_and_enable(0);
  DriveFeedback f;
  f.position_actual_pu = -123456;
  f.velocity_actual_pu_s = 98765;
  f.following_error_pu = -42;
  b.drive.set_feedback(f);
  b.master.sync(10 * kMs, 7);
  ASSERT_EQ(b.master.out.size(), 2u);
  can::DriveStatus status;
  ASSERT_TRUE(can::decode(b.master.out[0].frame, status).ok());
  EXPECT_EQ(status.statusword, 0x1237);
  EXPECT_EQ(status.position_actual_pu, -123456);
  can::DriveVelocity velocity;
  ASSERT_TRUE(can::decode(b.master.out[1].frame, velocity).ok());
  EXPECT_EQ(velocity.velocity_actual_pu_s, 98765);
  EXPECT_EQ(velocity.following_error_pu, -42);
  EXPECT_EQ(b.master.out[0].due_ns, 10 * kMs);
  EXPECT_EQ(b.master.out[1].due_ns, 10 * kMs);
  EXPECT_TRUE(
      is_upload(b.master.read(0x6064, 0, 11 * kMs), static_cast<std::uint32_t>(-123456), 4));
  EXPECT_TRUE(is_upload(b.master.read(0x606C, 0, 11 * kMs), 98765, 4));
  EXPECT_TRUE(is_upload(b.master.read(0x60F4, 0, 11 * kMs), static_cast<std::uint32_t>(-42), 4));
  for (int i = 2; i <= 5; ++i) {
    b.master.sync(i * 10 * kMs);
    EXPECT_EQ(b.master.out.size(), 2u);
  }
}

TEST(DriveCsp, NoPdosOutsideOperationalOrWhenSilent) {
  DriveBench b;
  b.master.sync(10 * kMs);
  EXPECT_TRUE(b.master.out.empty());  // pre-operational
  b.master.start(11 * kMs);
  b.master.nmt(can::NmtCommand::kStop, 12 * kMs);
  b.master.sync(20 * kMs);
  EXPECT_TRUE(b.master.out.empty());
  b.master.start(21 * kMs);
  b.drive.set_pdo_silent(true);
  b.master.sync(30 * kMs);
  EXPECT_TRUE(b.master.out.empty());
  b.drive.set_pdo_silent(false);
  b.master.sync(40 * kMs);
  EXPECT_EQ(b.master.out.size(), 2u);
}

TEST(DriveCsp, TransmissionTypeNSendsEveryNthSync) {
  DriveBench b;
  ASSERT_TRUE(is_download_ok(b.master.write(0x1801, 2, 3, 1, 0)));
  ASSERT_TRUE(is_download_ok(b.master.write(0x1800, 1, 0x80000181, 4, 0)));  // TPDO1 off
  b.master.start(1 * kMs);
  int velocity_frames = 0;
  for (int i = 1; i <= 9; ++i) {
    b.master.sync(i * 10 * kMs);
    EXPECT_TRUE(b.master.with_id(0x181).empty());
    velocity_frames += static_cast<int>(b.master.with_id(0x281).size());
    EXPECT_EQ(b.master.with_id(0x281).size(), i % 3 == 0 ? 1u : 0u) << i;
  }
  EXPECT_EQ(velocity_frames, 3);
}

TEST(DriveRpdoTimeout, QuickStopsWithEmcy8250AndClearsOnTheNextRpdo) {
  DriveBench b;
  ASSERT_TRUE(is_download_ok(b.master.write(0x1400, 5, 50, 2, 0)));
  EXPECT_EQ(b.drive.next_deadline_ns(), kNever);  // not armed before operation enabled
  b.start_and_enable(1 * kMs);                    // last RPDO at 3 ms
  EXPECT_EQ(b.drive.next_deadline_ns(), 53 * kMs);
  b.master.advance(53 * kMs - 1);
  EXPECT_TRUE(b.master.out.empty());
  b.master.advance(53 * kMs);
  EXPECT_EQ(b.drive.drive_state(), DriveState::kQuickStopActive);
  EXPECT_TRUE(b.drive.demand().quick_stop_active);
  ASSERT_EQ(b.master.emcys().size(), 1u);
  EXPECT_EQ(b.master.emcys()[0].error_code, kEmcyRpdoTimeout);
  EXPECT_EQ(b.master.emcys()[0].error_register, 0x11);
  EXPECT_EQ(b.master.out[0].due_ns, 53 * kMs);
  EXPECT_EQ(b.drive.next_deadline_ns(), kNever);
  b.feedback(0, 0, true);
  EXPECT_EQ(b.drive.drive_state(), DriveState::kSwitchOnDisabled);
  b.master.rpdo(kCwShutdown, 0, 60 * kMs);
  ASSERT_EQ(b.master.emcys().size(), 1u);
  EXPECT_EQ(b.master.emcys()[0].error_code, 0x0000);
  EXPECT_EQ(b.master.emcys()[0].error_register, 0x00);
  EXPECT_EQ(b.drive.drive_state(), DriveState::kReadyToSwitchOn);
}

TEST(DriveRpdoTimeout, RegularRpdosKeepTheDriveEnabled) {
  DriveBench b;
  ASSERT_TRUE(is_download_ok(b.master.write(0x1400, 5, 25, 2, 0)));
  b.start_and_enable(1 * kMs);
  for (int i = 1; i <= 100; ++i) {
    const std::int64_t t = i * 10 * kMs;
    b.master.advance(t);
    EXPECT_TRUE(b.master.out.empty());
    b.master.sync(t);
    b.master.rpdo(kCwEnableOperationCmd, i, t + 1 * kMs);
  }
  EXPECT_EQ(b.drive.drive_state(), DriveState::kOperationEnabled);
  EXPECT_EQ(b.drive.next_deadline_ns(), 1001 * kMs + 25 * kMs);
}

TEST(DriveRpdoTimeout, LateFrameRunsTheTimeoutFirst) {
  DriveBench b;
  ASSERT_TRUE(is_download_ok(b.master.write(0x1400, 5, 20, 2, 0)));
  b.start_and_enable(1 * kMs);  // deadline 23 ms; nobody calls advance
  b.master.rpdo(kCwEnableOperationCmd, 0, 30 * kMs);
  const auto emcys = b.master.emcys();
  ASSERT_EQ(emcys.size(), 2u);  // the timeout at 23 ms, then its reset by this RPDO
  EXPECT_EQ(emcys[0].error_code, kEmcyRpdoTimeout);
  EXPECT_EQ(b.master.out[0].due_ns, 23 * kMs);
  EXPECT_EQ(emcys[1].error_code, 0x0000);
  EXPECT_EQ(b.drive.drive_state(), DriveState::kQuickStopActive);
}

TEST(DriveFollowingError, WindowExceededForTheTimeOutFaultsWithEmcy8611) {
  DriveConfig config;
  config.following_error_window_pu = 1000;
  config.following_error_timeout_ms = 20;
  DriveBench b(config);
  b.start_and_enable(0);
  b.feedback(0, 1500);
  b.master.sync(10 * kMs);
  b.master.sync(20 * kMs);
  EXPECT_EQ(b.drive.drive_state(), DriveState::kOperationEnabled);
  EXPECT_TRUE(b.master.emcys().empty());
  b.master.sync(30 * kMs);  // above the window for 20 ms
  EXPECT_EQ(b.drive.drive_state(), DriveState::kFaultReactionActive);
  ASSERT_EQ(b.master.emcys().size(), 1u);
  EXPECT_EQ(b.master.emcys()[0].error_code, kEmcyFollowingError);
  EXPECT_EQ(b.master.emcys()[0].error_register, 0x01);
  ASSERT_TRUE(b.tpdo_statusword().has_value());
  EXPECT_EQ(*b.tpdo_statusword(), 0x021F | kSwCspFollowingError);
  EXPECT_EQ(b.master.out[0].frame.id, 0x081u);  // the EMCY before the TPDOs
  b.feedback(0, 1500, true);
  EXPECT_EQ(b.drive.drive_state(), DriveState::kFault);
  EXPECT_EQ(b.drive.statusword(), 0x0208 | kSwCspFollowingError);
  b.master.rpdo(kCwFaultResetCmd, 0, 35 * kMs);
  EXPECT_EQ(b.drive.drive_state(), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(b.drive.statusword() & kSwCspFollowingError, 0);
  ASSERT_EQ(b.master.emcys().size(), 1u);
  EXPECT_EQ(b.master.emcys()[0].error_code, 0x0000);
}

TEST(DriveFollowingError, DippingBackIntoTheWindowRestartsTheTimer) {
  DriveConfig config;
  config.following_error_window_pu = 1000;
  config.following_error_timeout_ms = 20;
  DriveBench b(config);
  b.start_and_enable(0);
  const std::int32_t errors[] = {-1500, 500, -1001, 1001};
  for (int i = 0; i < 4; ++i) {
    b.feedback(0, errors[i]);
    b.master.sync((i + 1) * 10 * kMs);
    EXPECT_EQ(b.drive.drive_state(), DriveState::kOperationEnabled) << i;
  }
  b.feedback(0, 1200);
  b.master.sync(50 * kMs);  // above since 30 ms
  EXPECT_EQ(b.drive.drive_state(), DriveState::kFaultReactionActive);
}

TEST(DriveFollowingError, WindowAllOnesSwitchesMonitoringOff) {
  DriveBench b;
  ASSERT_TRUE(is_download_ok(b.master.write(0x6065, 0, kFollowingErrorWindowOff, 4, 0)));
  ASSERT_TRUE(is_download_ok(b.master.write(0x6066, 0, 0, 2, 0)));
  b.start_and_enable(1 * kMs);
  b.feedback(0, 2'000'000'000);
  for (int i = 1; i <= 10; ++i) b.master.sync(i * 10 * kMs);
  EXPECT_EQ(b.drive.drive_state(), DriveState::kOperationEnabled);
}

TEST(DriveFollowingError, ZeroTimeOutFaultsAtTheFirstSync) {
  DriveBench b;
  ASSERT_TRUE(is_download_ok(b.master.write(0x6066, 0, 0, 2, 0)));
  b.start_and_enable(1 * kMs);
  b.feedback(0, 8193);  // default window 8192
  b.master.sync(10 * kMs);
  EXPECT_EQ(b.drive.drive_state(), DriveState::kFaultReactionActive);
}

TEST(DriveRpdo, WrongLengthIsNotProcessedAndRaisesEmcy) {
  DriveBench b;
  b.master.start(0);
  b.master.send(testing::make_frame(0x201, {0x06, 0x00, 0, 0, 0}), 1 * kMs);
  EXPECT_EQ(b.drive.drive_state(), DriveState::kSwitchOnDisabled);
  ASSERT_EQ(b.master.emcys().size(), 1u);
  EXPECT_EQ(b.master.emcys()[0].error_code, kEmcyPdoLengthError);
  EXPECT_EQ(b.master.emcys()[0].error_register, 0x11);
  b.master.send(testing::make_frame(0x201, {0x06, 0x00, 0, 0, 0, 0, 0}), 2 * kMs);
  ASSERT_EQ(b.master.emcys().size(), 1u);
  EXPECT_EQ(b.master.emcys()[0].error_code, kEmcyPdoLengthExceeded);
  b.master.rpdo(kCwShutdown, 0, 3 * kMs);
  EXPECT_EQ(b.drive.drive_state(), DriveState::kReadyToSwitchOn);
  ASSERT_EQ(b.master.emcys().size(), 1u);  // one error reset when both clear
  EXPECT_EQ(b.master.emcys()[0].error_code, 0x0000);
}

TEST(DriveRpdo, DisabledRpdoIsIgnored) {
  DriveBench b;
  ASSERT_TRUE(is_download_ok(b.master.write(0x1400, 1, 0x80000201, 4, 0)));
  b.master.start(0);
  b.master.rpdo(kCwShutdown, 0, 1 * kMs);
  EXPECT_EQ(b.drive.drive_state(), DriveState::kSwitchOnDisabled);
  EXPECT_TRUE(b.master.out.empty());
}

}  // namespace
}  // namespace zenith::plant::canopen
