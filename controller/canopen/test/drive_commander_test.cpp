// DriveCommander against scripted statuswords: the controlwords of each sequence, its waits and
// timeouts, and the targets it lets through.
#include <gtest/gtest.h>

#include "controller/canopen/drive_commander.hpp"

namespace zenith::ctl::canopen {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::uint16_t kSod = 0x0240, kRtso = 0x0231, kSo = 0x0233, kOe = 0x1237, kQsa = 0x0217,
                        kFra = 0x021F, kFault = 0x0208;

struct Commander : ::testing::Test {
  EventLog events;
  DriveCommanderConfig config;
  DriveCommander d{1, config, events};
  DriveStatusSample status;
  std::int64_t t = 0;

  /// A new TPDO1 with this statusword and position, then one cycle 10 ms later.
  DriveOutput step(std::uint16_t sw, std::int32_t position = 777) {
    status.statusword = sw;
    status.position_actual_pu = position;
    ++status.clock.count;
    t += 10 * kMs;
    return d.update(status, t);
  }
  /// One cycle without a new sample.
  DriveOutput stale() {
    t += 10 * kMs;
    return d.update(status, t);
  }
  int count(EventKind kind) const {
    int n = 0;
    for (std::size_t i = 0; i < events.size(); ++i) n += events[i].kind == kind ? 1 : 0;
    return n;
  }
};

TEST_F(Commander, SilentUntilTheFirstStatus) {
  EXPECT_FALSE(d.update(status, 0).send);
  EXPECT_EQ(d.state(), DriveState::kUnknown);
  const DriveOutput o = step(kSod);
  EXPECT_TRUE(o.send);
  EXPECT_EQ(o.controlword, kCwDisableVoltage);
  EXPECT_EQ(o.target_pu, 777);
}

TEST_F(Commander, EnableWalksTheStatesAndHoldsThePosition) {
  step(kSod, 500);
  d.enable(t);
  EXPECT_EQ(step(kSod, 500).controlword, kCwShutdown);
  EXPECT_EQ(stale().controlword, kCwShutdown) << "the same level until the state changes";
  EXPECT_EQ(step(kRtso, 501).controlword, kCwSwitchOn);
  const DriveOutput so = step(kSo, 502);
  EXPECT_EQ(so.controlword, kCwEnableOperation);
  EXPECT_EQ(so.target_pu, 502) << "the enabling RPDO carries the position actual";
  EXPECT_FALSE(d.enabled());
  EXPECT_FALSE(d.set_target_pu(9999, t));
  const DriveOutput oe = step(kOe, 503);
  EXPECT_TRUE(d.enabled());
  EXPECT_EQ(oe.controlword, kCwEnableOperation);
  EXPECT_EQ(oe.target_pu, 503);
  EXPECT_EQ(d.enable_position_pu(), 503);
  EXPECT_EQ(step(kOe, 510).target_pu, 503) << "held until the caller moves it";
  EXPECT_TRUE(d.set_target_pu(600, t));
  EXPECT_EQ(step(kOe, 503).target_pu, 600);
  EXPECT_EQ(count(EventKind::kDriveEnabled), 1);
}

TEST_F(Commander, EnableStepTimesOut) {
  step(kSod);
  d.enable(t);
  int waits = 0;  // the drive never answers the shutdown
  while (step(kSod).controlword == kCwShutdown && waits < 100) ++waits;
  EXPECT_EQ(waits, 50) << "500 ms, then one cycle past it";
  EXPECT_EQ(d.controlword(), kCwDisableVoltage);
  EXPECT_TRUE(d.failed());
  EXPECT_EQ(d.goal(), DriveGoal::kDisabled);
  ASSERT_EQ(count(EventKind::kDriveSequenceTimeout), 1);
  EXPECT_EQ(events[0].code, kSod);
  // A new request tries again.
  d.enable(t);
  EXPECT_FALSE(d.failed());
  EXPECT_EQ(step(kSod).controlword, kCwShutdown);
}

TEST_F(Commander, EnableTimesOutWithoutAnyStatus) {
  d.enable(0);
  for (int i = 0; i < 50; ++i) EXPECT_FALSE(stale().send);
  EXPECT_FALSE(d.failed());
  stale();
  EXPECT_TRUE(d.failed());
  EXPECT_EQ(count(EventKind::kDriveSequenceTimeout), 1);
}

TEST_F(Commander, TimeoutIsPerStateNotPerSequence) {
  step(kSod);
  d.enable(t);
  for (int i = 0; i < 40; ++i) step(kSod);  // 400 ms, within the 500 ms
  for (int i = 0; i < 40; ++i) step(kRtso);
  EXPECT_FALSE(d.failed());
  EXPECT_EQ(d.controlword(), kCwSwitchOn);
}

TEST_F(Commander, FaultResetIsARisingEdgeThenTheEnableSequence) {
  step(kFault);
  d.enable(t);
  EXPECT_EQ(step(kFault).controlword, kCwDisableVoltage) << "bit 7 low first";
  EXPECT_EQ(step(kFault).controlword, kCwFaultReset);
  EXPECT_EQ(step(kFault).controlword, kCwFaultReset) << "held until the drive leaves fault";
  EXPECT_EQ(step(kSod).controlword, kCwShutdown);
  EXPECT_EQ(step(kRtso).controlword, kCwSwitchOn);
  EXPECT_EQ(step(kSo).controlword, kCwEnableOperation);
  step(kOe);
  EXPECT_TRUE(d.enabled());
}

TEST_F(Commander, FaultResetIsRetriedThenGivenUp) {
  step(kFault);
  d.enable(t);
  std::vector<std::uint16_t> cw;
  for (int i = 0; i < 200 && !d.failed(); ++i) cw.push_back(step(kFault).controlword);
  EXPECT_TRUE(d.failed());
  EXPECT_EQ(count(EventKind::kDriveFaultResetFailed), 1);
  int edges = 0;
  for (std::size_t i = 1; i < cw.size(); ++i) {
    if (cw[i] == kCwFaultReset && cw[i - 1] != kCwFaultReset) ++edges;
  }
  EXPECT_EQ(edges, config.fault_reset_attempts);
  EXPECT_EQ(step(kFault).controlword, kCwDisableVoltage);
}

TEST_F(Commander, FaultReactionActiveIsWaitedFor) {
  step(kOe);
  d.enable(t);
  step(kOe);
  ASSERT_TRUE(d.enabled());
  EXPECT_EQ(step(kFra).controlword, kCwDisableVoltage);
  EXPECT_FALSE(d.enabled());
  EXPECT_EQ(count(EventKind::kDriveFault), 1);
  EXPECT_EQ(count(EventKind::kDriveLeftOperation), 1);
  EXPECT_EQ(step(kFault).controlword, kCwDisableVoltage) << "no automatic reset";
  EXPECT_EQ(d.goal(), DriveGoal::kDisabled);
  EXPECT_EQ(count(EventKind::kDriveFault), 1);
}

TEST_F(Commander, LeavingOperationOnItsOwnIsNotUndone) {
  step(kSod);
  d.enable(t);
  step(kSod);
  step(kRtso);
  step(kSo);
  step(kOe);
  ASSERT_TRUE(d.enabled());
  // RPDO timeout: quick stop with the drive's own ramp, then switch on disabled.
  EXPECT_EQ(step(kQsa).controlword, kCwQuickStop);
  EXPECT_EQ(count(EventKind::kDriveLeftOperation), 1);
  EXPECT_EQ(step(kSod).controlword, kCwDisableVoltage);
  EXPECT_EQ(step(kSod).controlword, kCwDisableVoltage);
  EXPECT_EQ(d.goal(), DriveGoal::kDisabled);
}

TEST_F(Commander, EnableFromQuickStopWaitsForTheRampThenDisablesVoltage) {
  step(kQsa);
  d.enable(t);
  int quick_stop_cycles = 0;
  while (step(kQsa).controlword == kCwQuickStop) ++quick_stop_cycles;
  EXPECT_EQ(quick_stop_cycles, 199) << "quick_stop_wait_ns of 2 s";
  EXPECT_EQ(d.controlword(), kCwDisableVoltage);
  EXPECT_FALSE(d.failed());
  EXPECT_EQ(step(kSod).controlword, kCwShutdown);
}

TEST_F(Commander, DisableIsGracefulAndForcedAfterItsTimeout) {
  step(kOe);
  EXPECT_EQ(d.controlword(), kCwSwitchOn) << "found running: brought down";
  d.disable(t);
  EXPECT_EQ(step(kOe).controlword, kCwSwitchOn);
  EXPECT_EQ(step(kSo).controlword, kCwShutdown);
  EXPECT_EQ(step(kRtso).controlword, kCwDisableVoltage);
  EXPECT_EQ(step(kSod).controlword, kCwDisableVoltage);
  EXPECT_TRUE(d.power_off());
  EXPECT_EQ(count(EventKind::kDriveDisabled), 1);

  step(kSod);
  d.enable(t);
  step(kSod);
  step(kRtso);
  step(kSo);
  step(kOe);
  d.disable(t);
  int waits = 0;  // the drive ignores the disable
  while (step(kOe).controlword == kCwSwitchOn && waits < 200) ++waits;
  EXPECT_EQ(waits, 100) << "1 s, then forced";
  EXPECT_EQ(d.controlword(), kCwDisableVoltage);
  EXPECT_EQ(count(EventKind::kDriveSequenceTimeout), 1);
}

TEST_F(Commander, QuickStopCommand) {
  step(kSod);
  d.enable(t);
  step(kSod);
  step(kRtso);
  step(kSo);
  step(kOe);
  d.quick_stop(t);
  EXPECT_FALSE(d.enabled());
  const DriveOutput o = step(kOe, 800);
  EXPECT_EQ(o.controlword, kCwQuickStop);
  EXPECT_EQ(o.target_pu, 800) << "no more targets: the position actual";
  EXPECT_EQ(step(kQsa).controlword, kCwQuickStop);
  EXPECT_EQ(step(kSod).controlword, kCwDisableVoltage);
  EXPECT_EQ(count(EventKind::kDriveLeftOperation), 0) << "asked for";
}

TEST_F(Commander, InvalidStatuswordChangesNothing) {
  step(kSod);
  d.enable(t);
  EXPECT_EQ(step(kSod).controlword, kCwShutdown);
  EXPECT_EQ(step(0x0009).controlword, kCwShutdown);
  EXPECT_EQ(d.state(), DriveState::kInvalid);
}

TEST_F(Commander, WarningAndNotRemoteAreReportedOnce) {
  step(kSod | 0x80);
  step(kSod | 0x80);
  step(kSod & ~0x200);
  step(kSod & ~0x200);
  EXPECT_EQ(count(EventKind::kDriveWarning), 1);
  EXPECT_EQ(count(EventKind::kDriveNotRemote), 1);
}

TEST_F(Commander, FrozenTargetsAndLargeSteps) {
  config.max_target_step_pu = 100;
  DriveCommander limited{1, config, events};
  status.statusword = kOe;
  status.position_actual_pu = 0;
  status.clock.count = 1;
  limited.enable(0);
  limited.update(status, 0);
  ASSERT_TRUE(limited.enabled());
  EXPECT_TRUE(limited.set_target_pu(100, 0));
  EXPECT_FALSE(limited.set_target_pu(201, 0));
  EXPECT_TRUE(limited.set_target_pu(0, 0));
  limited.freeze_targets(true);
  EXPECT_FALSE(limited.set_target_pu(1, 0));
  EXPECT_EQ(limited.target_pu(), 0);
}

}  // namespace
}  // namespace zenith::ctl::canopen
