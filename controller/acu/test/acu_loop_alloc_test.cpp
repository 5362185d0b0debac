// The whole 10 ms loop (bus receive and send, core, telemetry and status into the DDS rings)
// allocates nothing once the drives are enabled: AcuLoop in this process on the built-in bus in
// virtual time, against a zenith-plant process, counting operator new between two cycles far
// apart. (Cyclone DDS is C and allocates with malloc on its own threads, not through new.)
#include <gtest/gtest.h>

#include "bench/run/child_process.hpp"
#include "can_frames/sim/daemon_process.hpp"
#include "can_frames/sim/sim_bus.hpp"
#include "controller/acu/acu_loop.hpp"
#include "controller/acu/fault_events.hpp"
#include "tools/dds/domain_lease.hpp"
#include "tools/testing/allocation_counter.hpp"

using namespace zenith;

namespace {

struct AllocationProbe {
  std::uint64_t cycle = 0;
  long at_start = -1, at_end = -1;
  std::uint64_t start_cycle = 0, end_cycle = 0;
  ctl::AcuPhase phase_at_start = ctl::AcuPhase::kInit;
};

void probe(void* context, const ctl::AcuCore& core) {
  auto& p = *static_cast<AllocationProbe*>(context);
  ++p.cycle;
  if (p.at_start < 0 && core.phase() == ctl::AcuPhase::kHolding && p.cycle > 50) {
    p.at_start = zenith::testing::allocation_count();
    p.start_cycle = p.cycle;
    p.phase_at_start = core.phase();
  }
  if (p.at_start >= 0) {
    p.at_end = zenith::testing::allocation_count();
    p.end_cycle = p.cycle;
  }
}

bool never_stop() noexcept { return false; }

}  // namespace

TEST(AcuLoopAllocation, TheLoopAllocatesNothingAfterStartUp) {
  can::sim::DaemonProcess daemon(ZENITH_CANBUS_PATH, true);
  can::sim::SimBusControl control(daemon.socket_path());
  const dds::DomainLease lease;
  const dds_domainid_t domain = lease.id();
  bench::ChildProcess plant(ZENITH_PLANT_PATH, {"--bus", daemon.uri(), "--no-dds", "--quiet"}, "");

  ctl::AcuConfig config = ctl::default_acu_config();
  ctl::AcuCore core(config);
  ctl::AcuCommandRing commands;
  ctl::LoopSnapshot snapshot;
  ctl::AcuDds dds(domain, core.config().control, commands, snapshot, 4096);
  can::BusOptions options;
  options.client_name = "acu";
  can::sim::SimBus bus(daemon.socket_path(), options);
  control.start(2);

  ctl::AcuLoop loop(core, bus, &dds, &commands, &snapshot, &never_stop);
  AllocationProbe p;
  loop.set_cycle_hook(&probe, &p);
  const ctl::LoopEnd end = loop.run(3'000'000'000);  // 3 s of bus time, then the shutdown
  EXPECT_EQ(end, ctl::LoopEnd::kEndTime);
  ASSERT_GE(p.at_start, 0) << "never reached holding";
  EXPECT_EQ(p.phase_at_start, ctl::AcuPhase::kHolding);
  EXPECT_GT(p.end_cycle - p.start_cycle, 150u);
  EXPECT_EQ(p.at_end - p.at_start, 0)
      << "allocations in the loop between cycle " << p.start_cycle << " and " << p.end_cycle;
  EXPECT_GT(dds.stats().telemetry.published, 250u);
  EXPECT_EQ(loop.counters().telemetry_dropped, 0u);
}

// The same with the bus echoing the ACU's frames, as zenith-acu runs: the transmit queue
// releasing each frame on its echo, the SYNC supervision and the fault records.
TEST(AcuLoopAllocation, WithOwnFrameEchoesTheTransmitQueueAllocatesNothing) {
  can::sim::DaemonProcess daemon(ZENITH_CANBUS_PATH, true);
  can::sim::SimBusControl control(daemon.socket_path());
  const dds::DomainLease lease;
  bench::ChildProcess plant(ZENITH_PLANT_PATH, {"--bus", daemon.uri(), "--no-dds", "--quiet"}, "");

  ctl::AcuCore core(ctl::default_acu_config());
  ctl::AcuCommandRing commands;
  ctl::LoopSnapshot snapshot;
  ctl::AcuDds dds(lease.id(), core.config().control, commands, snapshot, 4096);
  can::BusOptions options;
  options.client_name = "acu";
  options.receive_own_frames = true;
  can::sim::SimBus bus(daemon.socket_path(), options);
  control.start(2);

  ctl::FaultEventRing faults;
  ctl::AcuLoop loop(core, bus, &dds, &commands, &snapshot, &never_stop, &faults);
  loop.set_own_frame_echo(true);
  AllocationProbe p;
  loop.set_cycle_hook(&probe, &p);
  EXPECT_EQ(loop.run(3'000'000'000), ctl::LoopEnd::kEndTime);
  ASSERT_GE(p.at_start, 0) << "never reached holding";
  EXPECT_GT(p.end_cycle - p.start_cycle, 150u);
  EXPECT_EQ(p.at_end - p.at_start, 0)
      << "allocations in the loop between cycle " << p.start_cycle << " and " << p.end_cycle;
  EXPECT_EQ(loop.transmitter().window(), 1u);
  EXPECT_GT(loop.transmitter().counters().sent, 1000u);
  EXPECT_EQ(loop.counters().sync_late, 0u);
}
