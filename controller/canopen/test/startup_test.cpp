// Network start-up against the real plant nodes: boot, probe, reset communication, SDO
// configuration, NMT start, and the failures that must name node, step and reason.
#include <gtest/gtest.h>

#include "controller/canopen/test/plant_rig.hpp"

namespace zenith::ctl::canopen {
namespace {

using testing::kMs;
using testing::Rig;
using testing::RigOptions;

std::uint32_t od_value(const plant::canopen::SlaveNode& node, std::uint16_t index,
                       std::uint8_t sub) {
  const plant::canopen::ObjectEntry* e = node.object_dictionary().find_entry(index, sub);
  return e == nullptr ? 0xDEADBEEF : e->value;
}

/// NMT frames the master sent with this command.
int nmt_sent(const Rig& rig, can::NmtCommand command) {
  int n = 0;
  for (const auto& l : rig.frames_with_id(0x000)) {
    if (l.sender == testing::InProcessBus::kMasterSender &&
        l.frame.frame.data[0] == static_cast<std::uint8_t>(command)) {
      ++n;
    }
  }
  return n;
}

void expect_safe(Rig& rig) {
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NE(rig.node(i).nmt_state(), can::NmtState::kOperational) << "node index " << i;
  }
  for (const auto& d : rig.drives) {
    EXPECT_EQ(d->drive_state(), plant::canopen::DriveState::kSwitchOnDisabled);
    EXPECT_FALSE(d->demand().power_stage_enabled);
  }
  EXPECT_EQ(nmt_sent(rig, can::NmtCommand::kStart), 0);
}

TEST(Startup, BootsConfiguresAndStartsAllSixNodes) {
  Rig rig;
  rig.start();
  ASSERT_TRUE(rig.run_until(MasterState::kOperational))
      << rig.master->startup_failure().message() << "\n"
      << rig.dump_events();
  EXPECT_LT(rig.t_ns, 300 * kMs) << "configuration runs at bus speed; then one heartbeat";
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(rig.node(i).nmt_state(), can::NmtState::kOperational) << i;
    EXPECT_EQ(od_value(rig.node(i), 0x1017, 0), 100u) << i;
  }
  for (const auto& e : rig.encoders) {
    EXPECT_EQ(od_value(*e, 0x6200, 0), 10u);
    EXPECT_EQ(od_value(*e, 0x1800, 2), 254u);
  }
  for (const auto& d : rig.drives) {
    EXPECT_EQ(od_value(*d, 0x6060, 0), 8u);
    EXPECT_EQ(od_value(*d, 0x6065, 0), 8192u);
    EXPECT_EQ(od_value(*d, 0x6066, 0), 50u);
    EXPECT_EQ(od_value(*d, 0x1400, 5), 100u);
    EXPECT_EQ(od_value(*d, 0x1800, 2), 1u);
    EXPECT_EQ(od_value(*d, 0x1801, 2), 1u);
  }
  for (int s = 0; s < kNodeCount; ++s) {
    EXPECT_EQ(rig.master->startup().boot_ups(s), 1);
    EXPECT_TRUE(rig.master->heartbeats().status(s).monitored);
    EXPECT_EQ(rig.master->startup().node_phase(s), NodeStartupPhase::kOperational);
  }
  // Freshly booted nodes need no reset; the boot-up raced the probe, whose answer is stray.
  EXPECT_EQ(rig.count_events(EventKind::kResetCommunication), 0);
  EXPECT_EQ(rig.count_events(EventKind::kNodeConfigured), 6);
  EXPECT_EQ(rig.count_events(EventKind::kStartupComplete), 1);
  EXPECT_EQ(nmt_sent(rig, can::NmtCommand::kStart), 6);
  EXPECT_EQ(rig.master->counters().tx_failed, 0u);
}

TEST(Startup, NodesAlreadyUpAreProbedThenResetAndConfigured) {
  Rig rig;
  rig.start();
  ASSERT_TRUE(rig.run_until(MasterState::kOperational));
  // A new controller process finds the network operational and configured by the old one.
  rig.kill_master();
  rig.idle(50 * kMs);
  rig.new_master();
  rig.start(/*power_on_first=*/false);
  ASSERT_TRUE(rig.run_until(MasterState::kOperational))
      << rig.master->startup_failure().message() << "\n"
      << rig.dump_events();
  EXPECT_EQ(rig.count_events(EventKind::kResetCommunication), 6);
  EXPECT_EQ(rig.count_events(EventKind::kBootUp), 6);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(rig.node(i).nmt_state(), can::NmtState::kOperational);
  }
}

TEST(Startup, StoppedNodeAnswersNoSdoAndIsResetAfterTheProbeTimeout) {
  Rig rig;
  rig.power_on_nodes(0);
  rig.bus.run_until(1 * kMs);
  // Someone left ENC2 stopped: it answers NMT only.
  rig.bus.master_output().send(can::encode(can::NmtFrame{can::NmtCommand::kStop, 0x12}));
  rig.bus.run_until(2 * kMs);
  ASSERT_EQ(rig.encoders[1]->nmt_state(), can::NmtState::kStopped);
  rig.start(false);
  ASSERT_TRUE(rig.run_until(MasterState::kOperational)) << rig.master->startup_failure().message();
  const Event* reset = rig.find_event(EventKind::kResetCommunication, 0x12);
  ASSERT_NE(reset, nullptr);
  // Three attempts of 200 ms each before the probe gives up, each noticed at the first cycle
  // past its timeout.
  EXPECT_GT(reset->t_ns, 600 * kMs);
  EXPECT_LE(reset->t_ns, 630 * kMs);
  EXPECT_EQ(rig.count_events(EventKind::kResetCommunication), 6);  // the others answered
}

TEST(Startup, WrongEncoderResolutionIsRefusedWithAClearMessage) {
  RigOptions o;
  o.encoders[1].counts_per_rev = 4096;  // a 12-bit encoder where 16 bits are configured
  Rig rig(o);
  rig.start();
  ASSERT_TRUE(rig.run_until(MasterState::kStartupFailed, 100)) << rig.dump_events();
  const StartupFailure& f = rig.master->startup_failure();
  EXPECT_EQ(f.error, StartupError::kStepFailed);
  EXPECT_EQ(f.node, 0x12);
  EXPECT_EQ(f.node_label, "ENC2");
  ASSERT_TRUE(f.has_step);
  EXPECT_EQ(f.step.step.index, 0x6001);
  EXPECT_EQ(f.step.step.subindex, 0);
  EXPECT_EQ(f.step.outcome, StepOutcome::kUnexpectedValue);
  EXPECT_EQ(f.step.value_read, 4096);
  EXPECT_EQ(f.message(),
            "start-up failed: ENC2 0x6001:00 encoder resolution (counts per revolution): read "
            "4096, expected 65536");
  rig.cycles(50);  // the safe-state writes run to completion
  expect_safe(rig);
  EXPECT_EQ(rig.count_events(EventKind::kStartupFailed, 0x12), 1);
  // No process data and no SYNC from a master that failed to start.
  const std::size_t end = rig.bus.log.size();
  rig.cycles(5);
  for (std::size_t i = end; i < rig.bus.log.size(); ++i) {
    EXPECT_NE(rig.bus.log[i].sender, testing::InProcessBus::kMasterSender);
  }
}

TEST(Startup, SdoAbortIsReportedWithTheAbortCodeAndItsName) {
  RigOptions o;
  o.master.startup.encoder_transmission_type = 253;  // RTR-only: the encoder refuses it
  Rig rig(o);
  rig.start();
  ASSERT_TRUE(rig.run_until(MasterState::kStartupFailed, 100));
  const StartupFailure& f = rig.master->startup_failure();
  ASSERT_TRUE(f.has_step);
  EXPECT_EQ(f.step.outcome, StepOutcome::kSdoFailed);
  EXPECT_EQ(f.step.sdo.outcome, SdoOutcome::kAborted);
  EXPECT_EQ(f.step.sdo.abort_code, 0x06090030u);
  EXPECT_EQ(f.step.step.index, 0x1800);
  EXPECT_EQ(f.step.step.subindex, 2);
  // Three encoders fail alike; the first one to answer is named.
  EXPECT_NE(f.message().find("0x1800:02 TPDO1 transmission type: write 253 refused: SDO abort "
                             "0x06090030 invalid_value (Invalid value for parameter (download "
                             "only))"),
            std::string_view::npos)
      << f.message();
  EXPECT_EQ(f.message().substr(0, 20), "start-up failed: ENC");
  rig.cycles(20);
  expect_safe(rig);
}

TEST(Startup, MissingNodeIsNamedAfterTheBootTimeout) {
  Rig rig;
  for (std::size_t i = 0; i < 5; ++i) rig.node(i).power_on(0, rig.bus.node_sink(i));  // no DRIVE3
  rig.start(false);
  ASSERT_TRUE(rig.run_until(MasterState::kStartupFailed, 400));
  const StartupFailure& f = rig.master->startup_failure();
  EXPECT_EQ(f.error, StartupError::kNoBootUp);
  EXPECT_EQ(f.node, 3);
  EXPECT_EQ(f.message(),
            "start-up failed: DRIVE3 (node 0x03): no boot-up within 2000 ms after NMT reset "
            "communication (node absent or not powered?)");
  // probe: 3 x 200 ms, then the boot timeout of 2 s (each seen at most one cycle late).
  EXPECT_GT(f.t_ns, 2600 * kMs);
  EXPECT_LE(f.t_ns, 2640 * kMs);
  rig.cycles(100);
  for (std::size_t i = 0; i < 5; ++i)
    EXPECT_NE(rig.node(i).nmt_state(), can::NmtState::kOperational);
}

TEST(Startup, AnotherDeviceAtADriveAddressIsRefusedByItsProfile) {
  RigOptions o;
  o.master.can.nodes.drive_nodes = {1, 2, 0x13};       // the map says DRIVE3 is node 0x13...
  o.master.can.nodes.encoder_nodes = {0x11, 0x12, 3};  // ...but the plant has an encoder there
  Rig rig(o);
  rig.start();
  ASSERT_TRUE(rig.run_until(MasterState::kStartupFailed, 100));
  const StartupFailure& f = rig.master->startup_failure();
  EXPECT_EQ(f.node, 0x13);
  EXPECT_NE(
      f.message().find("DRIVE3 0x1000:00 device type: CiA 402: read 0x00010196 (bits 0xFFFF = "
                       "406), expected 402"),
      std::string_view::npos)
      << f.message();
}

TEST(Startup, NodeRebootingDuringConfigurationIsConfiguredAgain) {
  Rig rig;
  rig.start();
  // Reboot DRIVE2 while its SDO steps run (they take a few ms at 1 Mbit/s).
  rig.bus.run_until(2 * kMs);
  ASSERT_EQ(rig.master->startup().node_phase(drive_slot(1)), NodeStartupPhase::kConfiguring);
  rig.drives[1]->power_off();
  rig.drives[1]->power_on(rig.bus.now(), rig.bus.node_sink(4));
  ASSERT_TRUE(rig.run_until(MasterState::kOperational)) << rig.master->startup_failure().message();
  EXPECT_EQ(rig.master->startup().boot_ups(drive_slot(1)), 2);
  EXPECT_EQ(rig.drives[1]->nmt_state(), can::NmtState::kOperational);
  EXPECT_EQ(od_value(*rig.drives[1], 0x1400, 5), 100u);
}

TEST(Startup, ShutdownDuringStartupAbandonsItAndStopsTheNodes) {
  Rig rig;
  rig.start();
  rig.bus.run_until(1 * kMs);
  rig.master->shutdown(rig.bus.now(), NmtAfterShutdown::kStopped, rig.bus.master_output());
  EXPECT_EQ(rig.master->state(), MasterState::kShutDown);
  rig.cycles(30);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(rig.node(i).nmt_state(), can::NmtState::kStopped);
}

}  // namespace
}  // namespace zenith::ctl::canopen
