// Bus::abort_pending on the built-in bus, in both time modes: a frame that waits for the bus
// comes back to its sender marked aborted and never goes on the bus; a frame already on the wire
// is not withdrawn; other nodes' frames are not touched.
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "can_frames/sim/daemon_process.hpp"
#include "can_frames/sim/sim_bus.hpp"
#include "can_frames/sim/test/sim_bus_test_frames.hpp"

namespace zenith::can::sim {
namespace {

using namespace test;  // the frames, options and faults these tests share

TEST(SimBusAbortVirtualTime, AWaitingFrameComesBackAbortedAndNeverGoesOnTheBus) {
  DaemonProcess daemon(ZENITH_CANBUS_PATH, true);
  SimBusControl control(daemon.socket_path());
  SimBus tx(daemon.socket_path(), named("tx", true)), rx(daemon.socket_path(), named("rx", false));
  control.add_fault(babbling(0x100, 0, 5 * kMs));
  const CanFilter ours[] = {{0x080, 0x7FF}, {0x201, 0x7FF}};
  ASSERT_EQ(rx.set_filters(ours), BusStatus::kOk);
  ASSERT_EQ(tx.set_filters(ours), BusStatus::kOk);
  control.start(2);
  std::vector<TimedFrame> at_rx;
  std::thread t([&] {
    TimedFrame f;
    while (rx.receive(f, 10 * kMs) == BusStatus::kOk) at_rx.push_back(f);
  });
  // 0x201 starves behind the babbling node; the SYNC that should overtake it cannot, in the
  // node's FIFO, unless 0x201 is withdrawn.
  ASSERT_EQ(tx.send(frame(0x201, 1)), BusStatus::kOk);
  ASSERT_EQ(tx.clock().sleep_until(1 * kMs), BusStatus::kOk);
  ASSERT_TRUE(tx.abort_pending());
  TimedFrame back;
  ASSERT_EQ(tx.receive(back, 1 * kMs), BusStatus::kOk);
  EXPECT_TRUE(back.own);
  EXPECT_TRUE(back.aborted);
  EXPECT_EQ(back.frame, frame(0x201, 1));
  EXPECT_EQ(back.t_ns, 1 * kMs);
  ASSERT_EQ(tx.send(frame(0x080, 7)), BusStatus::kOk);  // beats the babbling node at once
  TimedFrame echo;
  ASSERT_EQ(tx.receive(echo, 3 * kMs), BusStatus::kOk);
  EXPECT_EQ(echo.frame, frame(0x080, 7));
  EXPECT_FALSE(echo.aborted);
  EXPECT_LT(echo.t_ns, 1 * kMs + 400'000) << "a babbling frame's length at most, then the SYNC";
  ASSERT_EQ(tx.clock().sleep_until(10 * kMs), BusStatus::kOk);  // time runs on for rx
  t.join();
  ASSERT_EQ(at_rx.size(), 1u) << "the withdrawn frame never reached the other node";
  EXPECT_EQ(at_rx[0].frame.id, 0x080u);
}

TEST(SimBusAbortVirtualTime, AFrameOnTheWireIsNotWithdrawn) {
  DaemonProcess daemon(ZENITH_CANBUS_PATH, true);
  SimBusControl control(daemon.socket_path());
  SimBus tx(daemon.socket_path(), named("tx", true)), rx(daemon.socket_path(), named("rx", false));
  control.start(2);
  std::thread t([&] { rx.clock().sleep_until(5 * kMs); });
  ASSERT_EQ(tx.send(frame(0x201, 1)), BusStatus::kOk);
  ASSERT_EQ(tx.send(frame(0x202, 2)), BusStatus::kOk);
  // Wait past the start of the first: it is on the wire, the second waits behind it.
  ASSERT_EQ(tx.clock().sleep_until(10'000), BusStatus::kOk);
  ASSERT_TRUE(tx.abort_pending());
  std::vector<TimedFrame> got;
  TimedFrame f;
  while (tx.receive(f, 2 * kMs) == BusStatus::kOk) got.push_back(f);
  ASSERT_EQ(tx.clock().sleep_until(5 * kMs), BusStatus::kOk);
  t.join();
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].frame.id, 0x202u);
  EXPECT_TRUE(got[0].aborted) << "the waiting one comes back at once";
  EXPECT_EQ(got[1].frame.id, 0x201u);
  EXPECT_FALSE(got[1].aborted) << "the one on the wire ends and echoes";
}

TEST(SimBusAbortRealTime, AWaitingFrameComesBackAbortedOthersFramesStay) {
  DaemonProcess daemon(ZENITH_CANBUS_PATH, false);
  SimBusControl control(daemon.socket_path());
  BusOptions tx_options = named("tx", true), rx_options = named("rx", false);
  tx_options.filters = {{0x201, 0x7FF}};  // from the first frame on: not the babbling node's
  rx_options.filters = {{0x201, 0x7FF}, {0x203, 0x7FF}};
  SimBus tx(daemon.socket_path(), tx_options), other(daemon.socket_path(), named("o", false)),
      rx(daemon.socket_path(), rx_options);
  // The babbling node holds the bus for a while in real time too.
  const std::int64_t now = tx.clock().now_ns();
  control.add_fault(babbling(0x100, now, now + 300 * kMs));
  ASSERT_EQ(other.send(frame(0x203, 3)), BusStatus::kOk);
  ASSERT_EQ(tx.send(frame(0x201, 1)), BusStatus::kOk);
  ASSERT_TRUE(tx.abort_pending());
  TimedFrame back;
  ASSERT_EQ(tx.receive(back, tx.clock().now_ns() + 200 * kMs), BusStatus::kOk);
  EXPECT_TRUE(back.own && back.aborted);
  EXPECT_EQ(back.frame, frame(0x201, 1));
  std::vector<std::uint32_t> ids;
  TimedFrame f;
  while (rx.receive(f, rx.clock().now_ns() + 600 * kMs) == BusStatus::kOk) {
    ids.push_back(f.frame.id);
    if (f.frame.id == 0x203) break;
  }
  EXPECT_EQ(ids, (std::vector<std::uint32_t>{0x203})) << "the other node's frame went out";
}

TEST(SimBusAbort, AnObserverHasNothingToWithdraw) {
  DaemonProcess daemon(ZENITH_CANBUS_PATH, false);
  SimBus monitor(daemon.socket_path(), named("mon", false), true);
  EXPECT_FALSE(monitor.abort_pending());
}

}  // namespace
}  // namespace zenith::can::sim
