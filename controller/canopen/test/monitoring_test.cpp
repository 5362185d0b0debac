// Node monitoring against the real plant: heartbeat loss within the consumer timeout, a node
// rebooting mid-run, NMT state changes, EMCY and its error reset, missing PDOs.
#include <gtest/gtest.h>

#include "controller/canopen/test/plant_rig.hpp"

namespace zenith::ctl::canopen {
namespace {

using plant::canopen::DriveState;
using testing::kMs;
using testing::Rig;
using testing::RigOptions;

bool all_drives_in(const Rig& rig, DriveState state) {
  for (const auto& d : rig.drives) {
    if (d->drive_state() != state) return false;
  }
  return true;
}

TEST(Monitoring, HeartbeatLossIsDetectedWithinTheConsumerTimeout) {
  Rig rig;
  rig.startup_and_enable();
  rig.cycles(20);
  const int slot = encoder_slot(1);
  rig.encoders[1]->set_heartbeat_stopped(true);
  const std::int64_t last_heartbeat = rig.master->heartbeats().status(slot).last_ns;
  ASSERT_TRUE(rig.run_until([&] { return rig.find_event(EventKind::kHeartbeatLost, 0x12); }, 60));
  const Event& lost = *rig.find_event(EventKind::kHeartbeatLost, 0x12);
  // Consumer timeout 3 x 100 ms from the last heartbeat; the check runs every 10 ms cycle.
  EXPECT_GT(lost.t_ns - last_heartbeat, 300 * kMs);
  EXPECT_LE(lost.t_ns - last_heartbeat, 310 * kMs);
  EXPECT_EQ(lost.code, 300u);
  EXPECT_TRUE(rig.master->heartbeats().status(slot).lost);
  EXPECT_TRUE(rig.master->network_fault());
  EXPECT_EQ(rig.count_events(EventKind::kHeartbeatLost), 1) << "only the silent node";
  // Default reaction: the drives quick-stop (no motion without the whole network).
  EXPECT_EQ(rig.count_events(EventKind::kNodeFaultReaction, 0x12), 1);
  ASSERT_TRUE(rig.run_until([&] { return all_drives_in(rig, DriveState::kSwitchOnDisabled); }, 20));
  EXPECT_FALSE(rig.master->enable_drives(rig.t_ns)) << "no enabling with a node missing";

  rig.encoders[1]->set_heartbeat_stopped(false);
  ASSERT_TRUE(rig.run_until([&] { return !rig.master->network_fault(); }, 30));
  EXPECT_EQ(rig.count_events(EventKind::kHeartbeatResumed, 0x12), 1);
  EXPECT_TRUE(rig.master->enable_drives(rig.t_ns));
  EXPECT_TRUE(rig.run_until([&] { return rig.master->all_drives_enabled(); }, 20));
}

TEST(Monitoring, NoLossReportedWhileHeartbeatsArrive) {
  Rig rig;
  rig.startup_and_enable();
  rig.cycles(500);
  EXPECT_EQ(rig.count_events(EventKind::kHeartbeatLost), 0);
  EXPECT_FALSE(rig.master->network_fault());
  for (int s = 0; s < kNodeCount; ++s) {
    EXPECT_GE(rig.master->heartbeats().status(s).heartbeats, 50u);
  }
}

TEST(Monitoring, ReportOnlyReactionLeavesTheDrivesEnabled) {
  RigOptions o;
  o.master.node_fault_reaction = NodeFaultReaction::kReportOnly;
  Rig rig(o);
  rig.startup_and_enable();
  rig.encoders[0]->set_heartbeat_stopped(true);
  ASSERT_TRUE(rig.run_until([&] { return rig.find_event(EventKind::kHeartbeatLost, 0x11); }, 60));
  rig.cycles(5);
  EXPECT_TRUE(rig.master->all_drives_enabled());
  EXPECT_EQ(rig.count_events(EventKind::kNodeFaultReaction, 0x11), 1);
}

TEST(Monitoring, NodeRebootingMidRunIsAnEvent) {
  Rig rig;
  rig.startup_and_enable();
  rig.cycles(10);
  rig.encoders[2]->power_off();
  rig.cycles(5);
  rig.encoders[2]->power_on(rig.bus.now(), rig.bus.node_sink(2));
  rig.cycles(2);
  const Event* reboot = rig.find_event(EventKind::kNodeRebooted, 0x13);
  ASSERT_NE(reboot, nullptr) << rig.dump_events();
  EXPECT_EQ(rig.master->heartbeats().status(encoder_slot(2)).boot_ups, 2u);
  EXPECT_EQ(rig.master->heartbeats().status(encoder_slot(2)).state, can::NmtState::kPreOperational);
  EXPECT_TRUE(rig.master->network_fault());
  EXPECT_FALSE(rig.master->enable_drives(rig.t_ns));
  ASSERT_TRUE(rig.run_until([&] { return all_drives_in(rig, DriveState::kSwitchOnDisabled); }, 20));
  // The rebooted encoder lost its configuration (heartbeat 0 after power on): it goes silent
  // and is declared lost too; a new start-up brings it back.
  ASSERT_TRUE(rig.run_until([&] { return rig.find_event(EventKind::kHeartbeatLost, 0x13); }, 60));
}

TEST(Monitoring, NodeLeavingOperationalIsUnexpected) {
  Rig rig;
  rig.startup_and_enable();
  rig.bus.master_output().send(
      can::encode(can::NmtFrame{can::NmtCommand::kEnterPreOperational, 0x11}));
  ASSERT_TRUE(
      rig.run_until([&] { return rig.find_event(EventKind::kNmtStateUnexpected, 0x11); }, 30));
  const Event& e = *rig.find_event(EventKind::kNmtStateUnexpected, 0x11);
  EXPECT_EQ(e.code, 127u);
  EXPECT_EQ(e.detail, 5);
  EXPECT_TRUE(rig.master->network_fault());
  // The encoder stops its PDOs in pre-operational: missing after 3 cycles.
  ASSERT_TRUE(rig.run_until([&] { return rig.find_event(EventKind::kPdoMissing, 0x11); }, 10));
  EXPECT_EQ(rig.find_event(EventKind::kPdoMissing, 0x11)->code, 3u);
}

TEST(Monitoring, PdoDropoutIsCountedAndReported) {
  Rig rig;
  rig.startup_and_enable();
  rig.drives[1]->set_pdo_silent(true);
  rig.cycles(5);
  const DriveStatusSample& s = rig.master->inputs().drive_status(1);
  EXPECT_GE(s.clock.missing_cycles, 4u);
  EXPECT_EQ(rig.count_events(EventKind::kPdoMissing, 2), 2);  // TPDO1 and TPDO2
  rig.drives[1]->set_pdo_silent(false);
  rig.cycles(2);
  EXPECT_EQ(rig.master->inputs().drive_status(1).clock.missing_cycles, 0u);
  EXPECT_EQ(rig.count_events(EventKind::kPdoResumed, 2), 2);
}

TEST(Monitoring, EmcyIsRecordedAndItsErrorResetRecognised) {
  Rig rig;
  rig.startup_and_enable();
  const int slot = encoder_slot(0);
  rig.encoders[0]->raise_error(0x5010, rig.bus.now(), rig.bus.node_sink(0), {1, 2, 3, 4, 5});
  rig.cycles(1);
  const EmcyStatus& e = rig.master->emcys().status(slot);
  EXPECT_TRUE(e.error_active);
  EXPECT_EQ(e.error_code, 0x5010);
  EXPECT_EQ(e.error_register, 0x01);
  EXPECT_EQ(e.manufacturer_data, (std::array<std::uint8_t, 5>{1, 2, 3, 4, 5}));
  EXPECT_EQ(e.errors, 1u);
  const Event* ev = rig.find_event(EventKind::kEmcyError, 0x11);
  ASSERT_NE(ev, nullptr);
  EXPECT_EQ(ev->code, 0x5010u);
  EXPECT_EQ(ev->detail, 0x01);

  rig.encoders[0]->clear_error(0x5010, rig.bus.now(), rig.bus.node_sink(0));
  rig.cycles(1);
  EXPECT_FALSE(rig.master->emcys().status(slot).error_active);
  EXPECT_EQ(rig.master->emcys().status(slot).error_code, 0);
  EXPECT_EQ(rig.master->emcys().status(slot).last_error, 0x5010);
  EXPECT_EQ(rig.master->emcys().status(slot).resets, 1u);
  EXPECT_EQ(rig.count_events(EventKind::kEmcyReset, 0x11), 1);
  // An encoder EMCY is reported, not acted on: the drives stay enabled.
  EXPECT_TRUE(rig.master->all_drives_enabled());
}

}  // namespace
}  // namespace zenith::ctl::canopen
