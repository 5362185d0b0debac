// Drive faults and controller restarts against the real plant: fault -> fault reset ->
// re-enable; RPDO timeout while the controller is gone; a restart that finds drives in fault.
#include <gtest/gtest.h>

#include "can_frames/frames/emcy.hpp"
#include "can_frames/frames/pdo.hpp"
#include "controller/canopen/test/plant_rig.hpp"

namespace zenith::ctl::canopen {
namespace {

using plant::canopen::DriveState;
using testing::kMs;
using testing::Rig;
using testing::RigOptions;

std::vector<std::uint16_t> controlwords(const Rig& rig, std::uint8_t node, std::size_t from) {
  std::vector<std::uint16_t> v;
  for (const auto& l : rig.frames_with_id(0x200u + node, from)) {
    can::DriveCommand c;
    if (can::decode(l.frame.frame, c).ok()) v.push_back(c.controlword);
  }
  return v;
}

std::vector<std::uint16_t> emcy_codes(const Rig& rig, std::uint8_t node) {
  std::vector<std::uint16_t> v;
  for (const auto& l : rig.frames_with_id(0x080u + node)) {
    can::Emergency e;
    if (can::decode(l.frame.frame, e).ok()) v.push_back(e.error_code);
  }
  return v;
}

/// Moves all three joints for n cycles by step pu per cycle.
void move(Rig& rig, int n, std::int32_t step) {
  for (int k = 0; k < n; ++k) {
    for (int leg = 0; leg < 3; ++leg) {
      (void)rig.master->set_target_pu(leg, rig.master->drive(leg).target_pu() + step, rig.t_ns);
    }
    rig.cycle();
  }
}

void expect_enabled_where_it_stands(Rig& rig, int first_leg = 0, int last_leg = 2) {
  for (int leg = first_leg; leg <= last_leg; ++leg) {
    const auto u = static_cast<unsigned>(leg);
    EXPECT_EQ(rig.drives[u]->drive_state(), DriveState::kOperationEnabled) << leg;
    EXPECT_EQ(rig.master->drive(leg).enable_position_pu(), rig.position_pu[u]) << leg;
    EXPECT_EQ(rig.drives[u]->demand().csp_target_pu, rig.position_pu[u]) << "no jump, leg " << leg;
  }
}

TEST(Recovery, DriveFaultThenFaultResetThenReEnable) {
  Rig rig;
  rig.startup_and_enable();
  move(rig, 10, 500);
  rig.drives[1]->inject_fault(0x2310, rig.bus.now(), rig.bus.node_sink(4));  // over-current
  ASSERT_TRUE(rig.run_until(
      [&] { return rig.master->drive(1).state() == canopen::DriveState::kFault; }, 20));
  EXPECT_EQ(rig.count_events(EventKind::kDriveFault, 2), 1);
  EXPECT_EQ(rig.count_events(EventKind::kDriveLeftOperation, 2), 1);
  EXPECT_FALSE(rig.master->drive(1).enabled());
  EXPECT_FALSE(rig.master->all_drives_enabled());
  EXPECT_TRUE(rig.master->drive(0).enabled()) << "the other drives carry on";
  const EmcyStatus& emcy = rig.master->emcys().status(drive_slot(1));
  EXPECT_TRUE(emcy.error_active);
  EXPECT_EQ(emcy.error_code, 0x2310);
  EXPECT_EQ(emcy.error_register, 0x03);  // generic + current
  // No automatic reset: the drive stays in fault until asked.
  rig.cycles(20);
  EXPECT_EQ(rig.drives[1]->drive_state(), DriveState::kFault);

  const std::size_t from = rig.bus.log.size();
  ASSERT_TRUE(rig.master->enable_drives(rig.t_ns));
  ASSERT_TRUE(rig.run_until([&] { return rig.master->all_drives_enabled(); }, 20));
  std::vector<std::uint16_t> cw = controlwords(rig, 2, from);
  while (!cw.empty() && cw.front() == kCwDisableVoltage) cw.erase(cw.begin());
  ASSERT_GE(cw.size(), 4u);
  // Bit 7 rises (after at least one RPDO with it low), then the enable sequence.
  EXPECT_EQ(cw[0], kCwFaultReset);
  EXPECT_EQ(cw[1], kCwShutdown);
  EXPECT_EQ(cw[2], kCwSwitchOn);
  EXPECT_EQ(cw[3], kCwEnableOperation);
  EXPECT_EQ(controlwords(rig, 2, from).front(), kCwDisableVoltage);
  EXPECT_FALSE(rig.master->emcys().status(drive_slot(1)).error_active);  // error reset EMCY
  expect_enabled_where_it_stands(rig, 1, 1);
}

TEST(Recovery, FaultResetThatDoesNotClearGivesUp) {
  RigOptions o;
  o.master.drive.fault_reset_attempts = 2;
  o.master.drive.state_timeout_ns = 50 * kMs;
  Rig rig(o);
  rig.startup_and_enable();
  rig.drives[0]->inject_fault(0x7121, rig.bus.now(), rig.bus.node_sink(3));
  ASSERT_TRUE(rig.run_until(
      [&] { return rig.master->drive(0).state() == canopen::DriveState::kFault; }, 20));
  // A drive whose fault cannot be reset: it swallows the reset and faults again at once.
  rig.bus.drop = [&](const can::TimedFrame& f, int) {
    can::DriveCommand c;
    return f.frame.id == 0x201 && can::decode(f.frame, c).ok() && c.controlword == kCwFaultReset;
  };
  ASSERT_TRUE(rig.master->enable_drives(rig.t_ns));
  ASSERT_TRUE(
      rig.run_until([&] { return rig.find_event(EventKind::kDriveFaultResetFailed, 1); }, 50));
  EXPECT_TRUE(rig.master->drive(0).failed());
  EXPECT_EQ(rig.master->drive(0).goal(), DriveGoal::kDisabled);
  const Event& e = *rig.find_event(EventKind::kDriveFaultResetFailed, 1);
  EXPECT_GE(e.t_ns, rig.find_event(EventKind::kDriveFault, 1)->t_ns + 100 * kMs);
}

TEST(Recovery, RpdoTimeoutWhileTheControllerIsGoneThenRestart) {
  Rig rig;
  rig.startup_and_enable();
  move(rig, 20, 300);
  rig.kill_master();                         // no RPDO, no SYNC from now on
  rig.bus.run_until(rig.t_ns + 1 * kMs);     // the last cycle's RPDOs and SYNC
  std::array<std::int32_t, 3> stopped_at{};  // the joints reach the last latched target
  for (int leg = 0; leg < 3; ++leg) {
    stopped_at[static_cast<unsigned>(leg)] =
        rig.drives[static_cast<unsigned>(leg)]->demand().csp_target_pu;
  }
  rig.idle(400 * kMs);
  for (int leg = 0; leg < 3; ++leg) {
    const auto u = static_cast<unsigned>(leg);
    // RPDO timeout 100 ms: EMCY 0x8250, quick stop, switch on disabled after standstill.
    EXPECT_EQ(rig.drives[u]->drive_state(), DriveState::kSwitchOnDisabled) << leg;
    const std::vector<std::uint16_t> codes = emcy_codes(rig, static_cast<std::uint8_t>(leg + 1));
    ASSERT_FALSE(codes.empty());
    EXPECT_EQ(codes.back(), 0x8250);
    EXPECT_EQ(rig.position_pu[u], stopped_at[u]);
  }
  rig.new_master();
  rig.start(/*power_on_first=*/false);
  ASSERT_TRUE(rig.run_until(MasterState::kOperational)) << rig.master->startup_failure().message();
  EXPECT_EQ(rig.count_events(EventKind::kResetCommunication), 6);
  ASSERT_TRUE(rig.master->enable_drives(rig.t_ns));
  ASSERT_TRUE(rig.run_until([&] { return rig.master->all_drives_enabled(); }, 30))
      << rig.dump_events();
  expect_enabled_where_it_stands(rig);
  for (int leg = 0; leg < 3; ++leg) {
    EXPECT_EQ(rig.position_pu[static_cast<unsigned>(leg)], stopped_at[static_cast<unsigned>(leg)]);
  }
}

TEST(Recovery, QuickRestartFindsTheDrivesInFaultAndBringsThemBackUp) {
  Rig rig;
  rig.startup_and_enable();
  move(rig, 20, 300);
  rig.kill_master();
  rig.idle(20 * kMs);  // back before the RPDO timeout: the drives are still enabled
  for (const auto& d : rig.drives) ASSERT_EQ(d->drive_state(), DriveState::kOperationEnabled);
  rig.new_master();
  rig.start(false);
  // Reset communication takes the enabled drives out of operational: abort connection option
  // 0x6007 = 1 (the default) makes them fault with EMCY 0x8100.
  ASSERT_TRUE(rig.run_until(MasterState::kOperational)) << rig.master->startup_failure().message();
  for (int leg = 0; leg < 3; ++leg) {
    EXPECT_EQ(rig.drives[static_cast<unsigned>(leg)]->drive_state(), DriveState::kFault);
    const std::vector<std::uint16_t> codes = emcy_codes(rig, static_cast<std::uint8_t>(leg + 1));
    ASSERT_FALSE(codes.empty());
    EXPECT_EQ(codes.back(), 0x8100);
  }
  rig.cycles(2);
  EXPECT_EQ(rig.master->drive(2).state(), canopen::DriveState::kFault);
  ASSERT_TRUE(rig.master->enable_drives(rig.t_ns));
  ASSERT_TRUE(rig.run_until([&] { return rig.master->all_drives_enabled(); }, 30))
      << rig.dump_events();
  expect_enabled_where_it_stands(rig);
}

TEST(Recovery, RestartFindsADriveStillQuickStoppingAndWaitsForItsRamp) {
  RigOptions o;
  o.drives[0].abort_connection_option_code = 0;  // leaving operational does nothing
  Rig rig(o);
  rig.startup_and_enable();
  rig.kill_master();
  rig.idle(110 * kMs);  // RPDO timeout passed: quick stop active, still decelerating
  ASSERT_EQ(rig.drives[0]->drive_state(), DriveState::kQuickStopActive);
  rig.new_master();
  rig.physics_enabled = false;  // no SYNC consumer physics: the ramp takes as long as we say
  rig.start(false);
  ASSERT_TRUE(rig.run_until(MasterState::kOperational)) << rig.master->startup_failure().message();
  EXPECT_EQ(rig.master->drive(0).state(), canopen::DriveState::kQuickStopActive);
  ASSERT_TRUE(rig.master->enable_drives(rig.t_ns));
  rig.cycles(3);
  EXPECT_EQ(rig.master->drive(0).controlword(), kCwQuickStop) << "let the ramp finish";
  rig.physics_enabled = true;  // standstill comes
  ASSERT_TRUE(rig.run_until([&] { return rig.master->all_drives_enabled(); }, 30))
      << rig.dump_events();
  expect_enabled_where_it_stands(rig);
}

}  // namespace
}  // namespace zenith::ctl::canopen
