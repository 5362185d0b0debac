// The bus-wide faults on the real-time bus, through a real zenith-canbus in real time: a
// bus-off loses what is sent meanwhile (counted, per client too) and the bus works again once
// it is cleared; a babbling node keeps higher identifiers off the wire until it stops.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>

#include "can_frames/sim/daemon_process.hpp"
#include "can_frames/sim/sim_bus.hpp"
#include "can_frames/sim/test/sim_bus_test_frames.hpp"

namespace zenith::can::sim {
namespace {

using namespace test;  // the frames, options and faults these tests share

std::int64_t in_ms(SimBus& bus, std::int64_t ms) { return bus.clock().now_ns() + ms * kMs; }

const SimBusStatistics::PerClient* client(const SimBusStatistics& s, const char* name) {
  const auto it = std::find_if(s.clients.begin(), s.clients.end(),
                               [&](const auto& c) { return c.name == name; });
  return it == s.clients.end() ? nullptr : &*it;
}

TEST(SimBusRealTimeFaults, BusOffLosesWhatIsSentUntilCleared) {
  DaemonProcess daemon(ZENITH_CANBUS_PATH, false);
  SimBusControl control(daemon.socket_path());
  SimBus tx(daemon.socket_path(), named("tx")), rx(daemon.socket_path(), named("rx"));
  FaultRule off{};
  off.action = FaultAction::kBusOff;
  off.start_ns = 0;
  off.end_ns = INT64_MAX;
  control.add_fault(off);
  control.statistics();  // a round trip: the rule is in force
  ASSERT_EQ(tx.send(frame(0x185, 5)), BusStatus::kOk);
  ASSERT_EQ(tx.send(frame(0x186, 6)), BusStatus::kOk);
  TimedFrame got;
  EXPECT_EQ(rx.receive(got, in_ms(rx, 200)), BusStatus::kTimeout) << "lost to the bus-off";
  SimBusStatistics stats = control.statistics();
  EXPECT_EQ(stats.dropped, 2u);
  ASSERT_NE(client(stats, "tx"), nullptr);
  EXPECT_EQ(client(stats, "tx")->dropped, 2u);
  control.clear_faults();
  control.statistics();
  ASSERT_EQ(tx.send(frame(0x187, 7)), BusStatus::kOk);
  ASSERT_EQ(rx.receive(got, in_ms(rx, 2000)), BusStatus::kOk);
  EXPECT_EQ(got.frame, frame(0x187, 7));
  stats = control.statistics();
  EXPECT_EQ(stats.dropped, 2u) << "nothing lost once cleared";
}

TEST(SimBusRealTimeFaults, BabblingNodeStarvesHigherIdentifiersUntilCleared) {
  DaemonProcess daemon(ZENITH_CANBUS_PATH, false);
  SimBusControl control(daemon.socket_path());
  BusOptions rx_options = named("rx");
  rx_options.filters = {{0x500, 0x7FF}};  // not the babbling node's
  SimBus tx(daemon.socket_path(), named("tx")), rx(daemon.socket_path(), rx_options);
  control.add_fault(babbling(0x001, 0, INT64_MAX));
  control.statistics();
  ASSERT_EQ(tx.send(frame(0x500, 1)), BusStatus::kOk);
  TimedFrame got;
  EXPECT_EQ(rx.receive(got, in_ms(rx, 200)), BusStatus::kTimeout) << "starved";
  const SimBusStatistics stats = control.statistics();
  const auto babbled =
      std::find_if(stats.ids.begin(), stats.ids.end(), [](const auto& s) { return s.id == 0x001; });
  ASSERT_NE(babbled, stats.ids.end());
  EXPECT_GT(babbled->frames, 100u) << "200 ms of frames of about 130 bit at 1 Mbit/s";
  EXPECT_EQ(std::count_if(stats.ids.begin(), stats.ids.end(),
                          [](const auto& s) { return s.id == 0x500; }),
            0)
      << "0x500 never went";
  control.clear_faults();
  ASSERT_EQ(rx.receive(got, in_ms(rx, 2000)), BusStatus::kOk);
  EXPECT_EQ(got.frame, frame(0x500, 1)) << "it goes once the babbling stops";
}

}  // namespace
}  // namespace zenith::can::sim
