// Running the network against the real plant: enabling the drives, SYNC cycles with targets,
// position actual and status coming back, encoder samples, the SYNC counter, quick stop.
#include <gtest/gtest.h>

#include "can_frames/frames/pdo.hpp"
#include "can_frames/frames/sync.hpp"
#include "controller/canopen/test/plant_rig.hpp"

namespace zenith::ctl::canopen {
namespace {

using plant::canopen::DriveState;
using testing::kMs;
using testing::Rig;
using testing::RigOptions;

std::vector<can::DriveCommand> rpdos(const Rig& rig, int leg, std::size_t from = 0) {
  std::vector<can::DriveCommand> v;
  for (const auto& l : rig.frames_with_id(0x201u + static_cast<unsigned>(leg), from)) {
    can::DriveCommand c;
    if (can::decode(l.frame.frame, c).ok()) v.push_back(c);
  }
  return v;
}

// rpdos_in_cycle = false: cycle() sends SYNC only; the caller's send_drive_rpdos() sends the
// RPDOs after its compute, between two SYNCs, and the drives still go through their sequence.
TEST(Operation, RpdosOnRequestGoOutBetweenSyncs) {
  RigOptions options;
  options.master.cycle.rpdos_in_cycle = false;
  Rig rig(options);
  rig.start();
  const auto cycle_and_send = [&] {
    rig.cycle();
    rig.bus.run_until(rig.t_ns + 2 * kMs);
    rig.master->send_drive_rpdos(rig.t_ns + 2 * kMs, rig.bus.master_output());
  };
  for (int i = 0; i < 500 && rig.master->state() != MasterState::kOperational; ++i)
    cycle_and_send();
  ASSERT_EQ(rig.master->state(), MasterState::kOperational);
  ASSERT_TRUE(rig.master->enable_drives(rig.t_ns));
  for (int i = 0; i < 100 && !rig.master->all_drives_enabled(); ++i) cycle_and_send();
  ASSERT_TRUE(rig.master->all_drives_enabled());
  const auto syncs = rig.frames_with_id(0x080);
  const auto rpdos = rig.frames_with_id(0x201);
  ASSERT_GT(rpdos.size(), 3u);
  for (const auto& r : rpdos) {
    // Each RPDO lies 2 ms (plus wire time) after a SYNC, never right before one.
    std::int64_t after_sync = INT64_MAX;
    for (const auto& s : syncs) {
      if (s.frame.t_ns <= r.frame.t_ns) after_sync = r.frame.t_ns - s.frame.t_ns;
    }
    EXPECT_GE(after_sync, 2 * kMs);
    EXPECT_LT(after_sync, 3 * kMs);
  }
}

TEST(Operation, EnablingFollowsTheCia402SequenceWithoutAJump) {
  Rig rig;
  rig.startup_and_enable();
  for (int leg = 0; leg < 3; ++leg) {
    const auto u = static_cast<unsigned>(leg);
    EXPECT_EQ(rig.drives[u]->drive_state(), DriveState::kOperationEnabled);
    std::vector<can::DriveCommand> sent = rpdos(rig, leg);
    // Before enable_drives the commander holds the drive disabled (disable voltage).
    while (!sent.empty() && sent.front().controlword == kCwDisableVoltage) sent.erase(sent.begin());
    ASSERT_GE(sent.size(), 3u);
    // Shutdown, switch on, enable operation.
    EXPECT_EQ(sent[0].controlword, kCwShutdown);
    EXPECT_EQ(sent[1].controlword, kCwSwitchOn);
    EXPECT_EQ(sent[2].controlword, kCwEnableOperation);
    for (const can::DriveCommand& c : sent) {
      EXPECT_EQ(c.target_position_pu, rig.options_.initial_positions_pu[u]) << "no jump";
    }
    EXPECT_EQ(rig.master->drive(leg).enable_position_pu(), rig.options_.initial_positions_pu[u]);
    EXPECT_EQ(rig.drives[u]->demand().csp_target_pu, rig.options_.initial_positions_pu[u]);
  }
  EXPECT_EQ(rig.count_events(EventKind::kDriveEnabled), 3);
}

TEST(Operation, TargetsGoOutAndPositionActualAndStatusComeBack) {
  Rig rig;
  rig.startup_and_enable();
  std::array<std::int32_t, 3> target{};
  for (int k = 1; k <= 300; ++k) {
    for (int leg = 0; leg < 3; ++leg) {
      const auto u = static_cast<unsigned>(leg);
      target[u] = rig.master->drive(leg).enable_position_pu() + k * 100 * (leg + 1);
      ASSERT_TRUE(rig.master->set_target_pu(leg, target[u], rig.t_ns));
    }
    rig.cycle();
  }
  rig.cycle();  // the last target reaches the drive at this SYNC, its position at the next
  rig.cycle();
  for (int leg = 0; leg < 3; ++leg) {
    const auto u = static_cast<unsigned>(leg);
    const DriveStatusSample& s = rig.master->inputs().drive_status(leg);
    EXPECT_EQ(s.position_actual_pu, target[u]);
    EXPECT_EQ(s.statusword & 0x6F, 0x27) << std::hex << s.statusword;  // operation enabled
    EXPECT_GE(s.clock.count, 300u);
    EXPECT_EQ(s.clock.missing_cycles, 0u);
    EXPECT_EQ(rig.master->inputs().drive_velocity(leg).clock.missing_cycles, 0u);
    EXPECT_EQ(rig.drives[u]->demand().csp_target_pu, target[u]);
    const EncoderSample& e = rig.master->inputs().encoder(leg);
    EXPECT_EQ(e.position_counts, rig.sources[u].counts);
    EXPECT_GE(e.clock.count, 290u);
    EXPECT_LE(e.clock.missing_cycles, 1u);
  }
  EXPECT_NEAR(rig.master->drive_alpha_rad(0), 2 * 3.14159265358979 * target[0] / (1 << 20), 1e-9);
  EXPECT_EQ(rig.master->inputs().counters().wrong_length, 0u);
  EXPECT_EQ(rig.master->counters().rx_unknown_id, 0u);
  EXPECT_EQ(rig.count_events(EventKind::kPdoMissing), 0);
}

TEST(Operation, SyncCounterRunsOneTo240AndWraps) {
  Rig rig;
  rig.startup_and_enable();
  rig.cycles(250);
  std::vector<int> counters;
  for (const auto& l : rig.frames_with_id(0x080)) {
    can::Sync s;
    ASSERT_TRUE(can::decode(l.frame.frame, s).ok());
    counters.push_back(s.counter);
  }
  ASSERT_GT(counters.size(), 241u);
  EXPECT_EQ(counters[0], 1);
  for (std::size_t i = 1; i < counters.size(); ++i) {
    EXPECT_EQ(counters[i], counters[i - 1] == 240 ? 1 : counters[i - 1] + 1) << i;
  }
}

TEST(Operation, SyncWithoutCounterWhenTheOverflowIsZero) {
  RigOptions o;
  o.master.cycle.sync_counter_overflow = 0;
  Rig rig(o);
  rig.startup_and_enable();
  for (const auto& l : rig.frames_with_id(0x080)) EXPECT_EQ(l.frame.frame.len, 0);
}

TEST(Operation, QuickStopEndsInSwitchOnDisabled) {
  Rig rig;
  rig.startup_and_enable();
  rig.master->quick_stop_drives(rig.t_ns);
  ASSERT_TRUE(rig.run_until(
      [&] {
        for (const auto& d : rig.drives) {
          if (d->drive_state() != DriveState::kSwitchOnDisabled) return false;
        }
        return true;
      },
      20));
  for (int leg = 0; leg < 3; ++leg) {
    EXPECT_FALSE(rig.master->drive(leg).enabled());
    EXPECT_EQ(rig.master->drive(leg).goal(), DriveGoal::kQuickStop);
    EXPECT_FALSE(rig.master->set_target_pu(leg, 0, rig.t_ns));
  }
  // The drives passed through quick stop active (statusword x00x 0111).
  bool saw_quick_stop = false;
  for (const auto& l : rig.frames_with_id(0x181)) {
    can::DriveStatus s;
    if (can::decode(l.frame.frame, s).ok() && (s.statusword & 0x6F) == 0x07) saw_quick_stop = true;
  }
  EXPECT_TRUE(saw_quick_stop);
}

TEST(Operation, DisableGoesToSwitchOnDisabledThroughTheControlword) {
  Rig rig;
  rig.startup_and_enable();
  const std::size_t from = rig.bus.log.size();
  rig.master->disable_drives(rig.t_ns);
  rig.cycles(6);
  for (int leg = 0; leg < 3; ++leg) {
    EXPECT_EQ(rig.drives[static_cast<unsigned>(leg)]->drive_state(), DriveState::kSwitchOnDisabled);
    std::vector<can::DriveCommand> sent = rpdos(rig, leg, from);
    // RPDOs of the cycle before the request were still on their way.
    while (!sent.empty() && sent.front().controlword == kCwEnableOperation)
      sent.erase(sent.begin());
    ASSERT_GE(sent.size(), 3u);
    EXPECT_EQ(sent[0].controlword, kCwSwitchOn);  // disable operation
    EXPECT_EQ(sent[1].controlword, kCwShutdown);
    EXPECT_EQ(sent[2].controlword, kCwDisableVoltage);
  }
  EXPECT_EQ(rig.count_events(EventKind::kDriveDisabled), 3);
  EXPECT_EQ(rig.count_events(EventKind::kDriveLeftOperation), 0);
}

TEST(Operation, TargetsAreRefusedBeforeEnablingAndLargeStepsOnRequest) {
  RigOptions o;
  o.master.drive.max_target_step_pu = 5000;
  Rig rig(o);
  rig.start();
  ASSERT_TRUE(rig.run_until(MasterState::kOperational));
  EXPECT_FALSE(rig.master->set_target_pu(0, 1, rig.t_ns));
  ASSERT_TRUE(rig.master->enable_drives(rig.t_ns));
  ASSERT_TRUE(rig.run_until([&] { return rig.master->all_drives_enabled(); }, 20));
  const std::int32_t p0 = rig.master->drive(0).enable_position_pu();
  EXPECT_TRUE(rig.master->set_target_pu(0, p0 + 5000, rig.t_ns));
  EXPECT_FALSE(rig.master->set_target_pu(0, p0 + 10001, rig.t_ns));
  EXPECT_EQ(rig.master->drive(0).target_pu(), p0 + 5000);
  EXPECT_EQ(rig.count_events(EventKind::kTargetRejected, 1), 1);
  EXPECT_FALSE(rig.master->set_target_pu(3, 0, rig.t_ns));
}

TEST(Operation, ForeignAndMalformedFramesAreCountedNotDropped) {
  Rig rig;
  rig.startup_and_enable();
  FrameOutput& other = rig.bus.master_output();  // frames from "someone else" on the bus
  can::CanFrame short_pdo = can::encode(can::DriveStatus{2, 0x1237, 5});
  short_pdo.len = 5;
  other.send(short_pdo);
  other.send(can::encode(can::EncoderPosition{0x55, 7}));  // a node not in the map
  can::CanFrame enc_tpdo2;
  enc_tpdo2.id = 0x291;
  enc_tpdo2.len = 8;
  other.send(enc_tpdo2);
  can::CanFrame bad_heartbeat;
  bad_heartbeat.id = 0x711;
  bad_heartbeat.len = 1;
  bad_heartbeat.data[0] = 0x33;
  other.send(bad_heartbeat);
  can::CanFrame extended;
  extended.id = 0x181;
  extended.flags = can::kFlagExtended;
  other.send(extended);
  // The bus does not deliver a sender's frames back to it: deliver these to the master by hand.
  const MasterCounters before = rig.master->counters();
  const PdoCounters pdo_before = rig.master->inputs().counters();
  for (const can::CanFrame& f : {short_pdo, can::encode(can::EncoderPosition{0x55, 7}), enc_tpdo2,
                                 bad_heartbeat, extended}) {
    rig.master->on_frame(can::TimedFrame{f, rig.t_ns}, rig.bus.master_output());
  }
  const MasterCounters& after = rig.master->counters();
  EXPECT_EQ(after.rx_wrong_length, before.rx_wrong_length + 1);
  EXPECT_EQ(after.rx_unknown_id, before.rx_unknown_id + 2);
  EXPECT_EQ(after.rx_bad_value, before.rx_bad_value + 1);
  EXPECT_EQ(after.rx_extended, before.rx_extended + 1);
  EXPECT_EQ(rig.master->inputs().counters().wrong_length, pdo_before.wrong_length + 1);
  EXPECT_EQ(rig.master->inputs().drive_status(1).position_actual_pu,
            rig.options_.initial_positions_pu[1])
      << "a wrong-length PDO must not touch the sample";
}

}  // namespace
}  // namespace zenith::ctl::canopen
