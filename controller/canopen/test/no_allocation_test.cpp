// The master's per-frame and per-cycle calls allocate nothing: a whole session against the real
// plant (start-up, enabling, cycles with targets, a drive fault and its reset, a heartbeat loss,
// an SDO failure path, shutdown), with every master call counted.
#include <gtest/gtest.h>

#include "controller/canopen/test/plant_rig.hpp"
#include "tools/testing/allocation_counter.hpp"

namespace zenith::ctl::canopen {
namespace {

using testing::kMs;
using testing::Rig;
using testing::RigOptions;

TEST(NoAllocation, AWholeSessionThroughTheMaster) {
  Rig rig;
  rig.startup_and_enable();
  for (int k = 0; k < 200; ++k) {
    for (int leg = 0; leg < 3; ++leg) {
      rig.bus.measured(
          [&] { (void)rig.master->set_target_rad(leg, 0.01 * k * (leg + 1), rig.t_ns); });
    }
    rig.cycle();
  }
  rig.drives[0]->inject_fault(0x2310, rig.bus.now(), rig.bus.node_sink(3));
  rig.cycles(3);
  rig.bus.measured([&] { (void)rig.master->enable_drives(rig.t_ns); });
  rig.cycles(10);
  rig.encoders[1]->set_heartbeat_stopped(true);
  rig.cycles(40);
  rig.encoders[1]->set_heartbeat_stopped(false);
  rig.cycles(20);
  std::array<char, 200> buf{};
  const EventLog& events = rig.master->events();
  rig.bus.measured([&] {
    for (std::size_t i = 0; i < events.size(); ++i) {
      (void)format_event(events[i], rig.master->nodes().label_of(events[i].node), buf);
    }
  });
  rig.bus.measured([&] {
    rig.master->shutdown(rig.t_ns, NmtAfterShutdown::kPreOperational, rig.bus.master_output());
  });
  ASSERT_TRUE(rig.run_until(MasterState::kShutDown, 100));
  EXPECT_GT(rig.bus.master_calls, 1000);
  EXPECT_EQ(rig.bus.master_allocations, 0);
  EXPECT_GE(rig.count_events(EventKind::kHeartbeatLost), 1);
}

TEST(NoAllocation, AFailedStartupAndItsMessage) {
  RigOptions o;
  o.encoders[0].counts_per_rev = 8192;
  Rig rig(o);
  rig.start();
  ASSERT_TRUE(rig.run_until(MasterState::kStartupFailed, 100));
  rig.cycles(30);
  // Start again (the caller may retry), and fail again.
  rig.bus.measured([&] { ASSERT_TRUE(rig.master->start(rig.t_ns, rig.bus.master_output())); });
  ASSERT_TRUE(rig.run_until(MasterState::kStartupFailed, 300));
  EXPECT_FALSE(rig.master->startup_failure().message().empty());
  EXPECT_EQ(rig.bus.master_allocations, 0);
}

}  // namespace
}  // namespace zenith::ctl::canopen
