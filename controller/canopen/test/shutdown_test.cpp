// Shutdown against the real plant: motion stops, every drive ends in switch on disabled through
// the controlword, and only then the NMT command; nothing is sent afterwards.
#include <gtest/gtest.h>

#include "can_frames/frames/pdo.hpp"
#include "controller/canopen/test/plant_rig.hpp"

namespace zenith::ctl::canopen {
namespace {

using plant::canopen::DriveState;
using testing::kMs;
using testing::Rig;
using testing::RigOptions;

/// Whether any drive was in operation enabled at any SYNC after log index `from`.
bool any_tpdo_enabled_after(const Rig& rig, std::size_t from) {
  for (std::size_t i = from; i < rig.bus.log.size(); ++i) {
    can::DriveStatus s;
    if (can::decode(rig.bus.log[i].frame.frame, s).ok() && (s.statusword & 0x6F) == 0x27) {
      return true;
    }
  }
  return false;
}

void ramp(Rig& rig, int cycles) {
  for (int k = 0; k < cycles; ++k) {
    for (int leg = 0; leg < 3; ++leg) {
      ASSERT_TRUE(
          rig.master->set_target_pu(leg, rig.master->drive(leg).target_pu() + 2000, rig.t_ns));
    }
    rig.cycle();
  }
}

TEST(Shutdown, DisablesEveryDriveThenTakesTheNodesToPreOperational) {
  Rig rig;
  rig.startup_and_enable();
  ramp(rig, 20);
  const std::size_t from = rig.bus.log.size();
  rig.master->shutdown(rig.t_ns, NmtAfterShutdown::kPreOperational, rig.bus.master_output());
  EXPECT_EQ(rig.master->state(), MasterState::kShuttingDown);
  EXPECT_FALSE(rig.master->set_target_pu(0, 0, rig.t_ns)) << "motion is frozen";
  ASSERT_TRUE(rig.run_until(MasterState::kShutDown, 100)) << rig.dump_events();
  rig.cycles(2);
  for (const auto& d : rig.drives) {
    EXPECT_EQ(d->drive_state(), DriveState::kSwitchOnDisabled);
    EXPECT_FALSE(d->demand().power_stage_enabled);
  }
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(rig.node(i).nmt_state(), can::NmtState::kPreOperational) << i;
  }
  EXPECT_EQ(rig.count_events(EventKind::kShutdownComplete), 1);
  EXPECT_EQ(rig.count_events(EventKind::kShutdownForced), 0);
  EXPECT_EQ(rig.count_events(EventKind::kDriveDisabled), 3);
  EXPECT_EQ(rig.master->shutdown_sequence().forced_drives(), 0);
  // The NMT command came only after every drive had reported switch on disabled.
  std::size_t nmt = 0;
  std::array<std::size_t, 3> disabled_at{};
  for (std::size_t i = from; i < rig.bus.log.size(); ++i) {
    const can::CanFrame& f = rig.bus.log[i].frame.frame;
    if (f.id == 0x000 && f.data[0] == 0x80 && nmt == 0) nmt = i;
    can::DriveStatus s;
    if (can::decode(f, s).ok() && (s.statusword & 0x4F) == 0x40 && disabled_at[s.node - 1] == 0) {
      disabled_at[s.node - 1] = i;
    }
  }
  ASSERT_GT(nmt, 0u);
  for (std::size_t at : disabled_at) {
    EXPECT_GT(at, 0u);
    EXPECT_LT(at, nmt);
  }
  // Nothing from the master after it shut down.
  const std::size_t end = rig.bus.log.size();
  rig.cycles(10);
  for (std::size_t i = end; i < rig.bus.log.size(); ++i) {
    EXPECT_NE(rig.bus.log[i].sender, testing::InProcessBus::kMasterSender);
  }
}

TEST(Shutdown, HoldsPositionUntilStandstillBeforeDisabling) {
  Rig rig;
  rig.startup_and_enable();
  ramp(rig, 10);
  const std::array<std::int32_t, 3> targets{rig.master->drive(0).target_pu(),
                                            rig.master->drive(1).target_pu(),
                                            rig.master->drive(2).target_pu()};
  rig.master->shutdown(rig.t_ns, NmtAfterShutdown::kNone, rig.bus.master_output());
  ASSERT_TRUE(rig.run_until(MasterState::kShutDown, 100));
  for (int leg = 0; leg < 3; ++leg) {
    const auto u = static_cast<unsigned>(leg);
    EXPECT_EQ(rig.position_pu[u], targets[u]) << "stopped at the last target, leg " << leg;
    EXPECT_EQ(rig.drives[u]->drive_state(), DriveState::kSwitchOnDisabled);
  }
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(rig.node(i).nmt_state(), can::NmtState::kOperational) << "kNone sends no NMT";
  }
}

TEST(Shutdown, ADriveThatDoesNotStopIsQuickStoppedThenDisabled) {
  Rig rig;
  rig.startup_and_enable();
  rig.creep_pu[2] = 1;
  rig.creep_step_pu[2] = 5000;  // leg 3 keeps moving whatever its target
  rig.master->shutdown(rig.t_ns, NmtAfterShutdown::kStopped, rig.bus.master_output());
  ASSERT_TRUE(rig.run_until(MasterState::kShutDown, 400)) << rig.dump_events();
  rig.cycles(1);  // the NMT frames reach the nodes
  EXPECT_GE(rig.t_ns, 2000 * kMs) << "after the standstill timeout";
  for (const auto& d : rig.drives) EXPECT_EQ(d->drive_state(), DriveState::kSwitchOnDisabled);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(rig.node(i).nmt_state(), can::NmtState::kStopped);
}

TEST(Shutdown, ADriveThatNeverConfirmsIsSentNmtStop) {
  RigOptions o;
  o.master.shutdown.disable_timeout_ns = 200 * kMs;
  Rig rig(o);
  rig.startup_and_enable();
  // DRIVE2 stops reporting and ignores its RPDOs (a cut-off receiver).
  rig.drives[1]->set_pdo_silent(true);
  rig.bus.drop = [](const can::TimedFrame& f, int) { return f.frame.id == 0x202; };
  rig.master->shutdown(rig.t_ns, NmtAfterShutdown::kPreOperational, rig.bus.master_output());
  const std::int64_t begin = rig.t_ns;
  ASSERT_TRUE(rig.run_until(MasterState::kShutDown, 100)) << rig.dump_events();
  EXPECT_LT(rig.t_ns - begin, 300 * kMs) << "a silent drive makes the sequence skip the hold";
  EXPECT_EQ(rig.master->shutdown_sequence().forced_drives(), 1);
  EXPECT_EQ(rig.count_events(EventKind::kShutdownForced, 2), 1);
  rig.bus.run_until(rig.t_ns + 1 * kMs);
  EXPECT_EQ(rig.drives[1]->nmt_state(), can::NmtState::kStopped);
  // Its own RPDO timeout (quick stop) or, leaving operational while enabled, its abort
  // connection option (0x6007 = 1: fault) has switched the power stage off.
  rig.cycles(20);
  const DriveState s = rig.drives[1]->drive_state();
  EXPECT_TRUE(s == DriveState::kSwitchOnDisabled || s == DriveState::kFault)
      << plant::canopen::to_string(s);
  EXPECT_FALSE(rig.drives[1]->demand().power_stage_enabled);
  EXPECT_EQ(rig.drives[0]->drive_state(), DriveState::kSwitchOnDisabled);
  EXPECT_EQ(rig.drives[0]->nmt_state(), can::NmtState::kPreOperational);
}

TEST(Shutdown, NoDriveIsEnabledAfterShutdownEvenIfAskedAgain) {
  Rig rig;
  rig.startup_and_enable();
  rig.master->shutdown(rig.t_ns, NmtAfterShutdown::kPreOperational, rig.bus.master_output());
  ASSERT_TRUE(rig.run_until(MasterState::kShutDown, 100));
  EXPECT_FALSE(rig.master->enable_drives(rig.t_ns));
  const std::size_t from = rig.bus.log.size();
  rig.cycles(20);
  EXPECT_FALSE(any_tpdo_enabled_after(rig, from));
}

}  // namespace
}  // namespace zenith::ctl::canopen
