// SocketCanBus on a real vcan interface: these skip, with the reason, on kernels without CAN
// (vcan_test_support.hpp). Each test owns the ids whose low 11 bits lie in its range (0x110,
// 0x120, ...): tests run in parallel processes on the same interface.
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <vector>

#include "can_frames/bus/real_time_clock.hpp"
#include "can_frames/socketcan/socketcan_bus.hpp"
#include "can_frames/socketcan/test/vcan_test_support.hpp"
#include "tools/testing/allocation_counter.hpp"

namespace zenith::can {
namespace {

using vcan_test::frame;
using vcan_test::open_filtered;
using vcan_test::receive_within;
using vcan_test::VcanTest;

constexpr std::int64_t kMs = 1'000'000;
constexpr std::uint32_t kRangeMask = 0x7F0;  // a range is 16 ids

using SocketCanBusTest = VcanTest;

BusOptions own_frames(bool on) {
  BusOptions o;
  o.receive_own_frames = on;
  return o;
}

BusOptions error_frames(bool on) {
  BusOptions o;
  o.receive_error_frames = on;
  return o;
}

TEST_F(SocketCanBusTest, TheOtherSocketReceivesTheSenderDoesNot) {
  auto sender = open_filtered(0x110, kRangeMask, own_frames(false));
  auto receiver = open_filtered(0x110, kRangeMask);
  const CanFrame rtr4 = [] {
    CanFrame f = frame(0x114, kFlagRtr, {});
    f.len = 4;
    return f;
  }();
  const std::vector<CanFrame> frames = {
      frame(0x111, 0, {1, 2, 3}),
      frame(0x112, 0, {0xFF, 0xEE, 0xDD, 0xCC, 0xBB, 0xAA, 0x99, 0x88}),
      frame(0x113, 0, {}),
      rtr4,
      frame(0x1ABCD115, kFlagExtended, {0x42, 0x43}),
      frame(0x00000116, kFlagExtended | kFlagRtr, {}),
  };
  for (const CanFrame& f : frames) ASSERT_EQ(sender->send(f), BusStatus::kOk);
  for (const CanFrame& f : frames) {
    TimedFrame got;
    ASSERT_EQ(receive_within(*receiver, got, 1'000 * kMs), BusStatus::kOk);
    EXPECT_EQ(got.frame, f);
  }
  TimedFrame none;
  EXPECT_EQ(receive_within(*sender, none, 50 * kMs), BusStatus::kTimeout)
      << "receive_own_frames is off: the sender must not see its frames";
  EXPECT_EQ(receive_within(*receiver, none, 10 * kMs), BusStatus::kTimeout);
  EXPECT_EQ(sender->stats().tx_frames, frames.size());
  EXPECT_EQ(sender->stats().rx_frames, 0u);
  EXPECT_EQ(receiver->stats().rx_frames, frames.size());
  EXPECT_EQ(receiver->stats().rx_overruns, 0u);
  EXPECT_EQ(receiver->uri(), "socketcan:" + vcan_test::interface_name());
}

TEST_F(SocketCanBusTest, TheSenderGetsItsEchoWhenAsked) {
  auto sender = open_filtered(0x120, kRangeMask, own_frames(true));
  auto other = open_filtered(0x120, kRangeMask);
  const CanFrame f = frame(0x121, 0, {0xCA, 0xFE});
  ASSERT_EQ(sender->send(f), BusStatus::kOk);
  TimedFrame echo, seen;
  ASSERT_EQ(receive_within(*sender, echo, 1'000 * kMs), BusStatus::kOk);
  EXPECT_EQ(echo.frame, f);
  EXPECT_TRUE(echo.own) << "the kernel marks the echo MSG_CONFIRM";
  ASSERT_EQ(receive_within(*other, seen, 1'000 * kMs), BusStatus::kOk);
  EXPECT_EQ(seen.frame, f);
  EXPECT_FALSE(seen.own);
  EXPECT_EQ(sender->stats().rx_frames, 1u);
}

TEST_F(SocketCanBusTest, KernelFiltersPassOnlyMatchingIds) {
  auto sender = open_filtered(0x5C0, kRangeMask);
  auto receiver = open_filtered(0x5C0, kRangeMask);
  const std::array<CanFilter, 2> filters = {CanFilter{0x5C1, 0x7FF}, CanFilter{0x5C8, 0x7F8}};
  ASSERT_EQ(receiver->set_filters(filters), BusStatus::kOk);
  for (const std::uint32_t id : {0x5C0u, 0x5C1u, 0x5C2u, 0x5C7u, 0x5C8u, 0x5CBu, 0x5CFu}) {
    ASSERT_EQ(sender->send(frame(id, 0, {static_cast<std::uint8_t>(id)})), BusStatus::kOk);
  }
  // CanFilter compares id bits only: the extended id 0x000005C1 passes the standard filter.
  ASSERT_EQ(sender->send(frame(0x5C1, kFlagExtended, {})), BusStatus::kOk);
  const std::vector<CanFrame> expected = {frame(0x5C1, 0, {0xC1}), frame(0x5C8, 0, {0xC8}),
                                          frame(0x5CB, 0, {0xCB}), frame(0x5CF, 0, {0xCF}),
                                          frame(0x5C1, kFlagExtended, {})};
  for (const CanFrame& e : expected) {
    TimedFrame got;
    ASSERT_EQ(receive_within(*receiver, got, 1'000 * kMs), BusStatus::kOk);
    EXPECT_EQ(got.frame, e);
  }
  TimedFrame none;
  EXPECT_EQ(receive_within(*receiver, none, 50 * kMs), BusStatus::kTimeout);

  // An empty list receives everything (other tests' frames too: look for ours).
  ASSERT_EQ(receiver->set_filters({}), BusStatus::kOk);
  ASSERT_EQ(sender->send(frame(0x5C2, 0, {0x99})), BusStatus::kOk);
  bool found = false;
  for (int i = 0; i < 1000 && !found; ++i) {
    TimedFrame got;
    ASSERT_EQ(receive_within(*receiver, got, 1'000 * kMs), BusStatus::kOk);
    found = got.frame == frame(0x5C2, 0, {0x99});
  }
  EXPECT_TRUE(found);

  std::array<CanFilter, kMaxFilters + 1> too_many{};
  EXPECT_EQ(receiver->set_filters(too_many), BusStatus::kError);
  EXPECT_EQ(receiver->set_filters(std::span(too_many).first(kMaxFilters)), BusStatus::kOk);
  EXPECT_THROW(SocketCanBus(vcan_test::interface_name(), {}, too_many), BusError);
}

TEST_F(SocketCanBusTest, TimestampsAreKernelTimesOnTheMonotonicClock) {
  auto sender = open_filtered(0x130, kRangeMask);
  auto receiver = open_filtered(0x130, kRangeMask);
  EXPECT_TRUE(receiver->kernel_timestamps());
  std::int64_t previous_ns = 0;
  for (int i = 0; i < 20; ++i) {
    const std::int64_t before_ns = monotonic_now_ns();
    ASSERT_EQ(sender->send(frame(0x131, 0, {static_cast<std::uint8_t>(i)})), BusStatus::kOk);
    TimedFrame got;
    ASSERT_EQ(receive_within(*receiver, got, 1'000 * kMs), BusStatus::kOk);
    const std::int64_t after_ns = monotonic_now_ns();
    // Stamped by the kernel between our send and our receive (1 ms for the conversion).
    EXPECT_GE(got.t_ns, before_ns - 1 * kMs);
    EXPECT_LE(got.t_ns, after_ns);
    EXPECT_GT(got.t_ns, previous_ns);
    previous_ns = got.t_ns;
    RealTimeClock().sleep_until(monotonic_now_ns() + 1 * kMs);
  }
  // Frames queued while we were away keep their arrival times, not our reading time.
  const std::int64_t sent_ns = monotonic_now_ns();
  ASSERT_EQ(sender->send(frame(0x132, 0, {})), BusStatus::kOk);
  RealTimeClock().sleep_until(monotonic_now_ns() + 30 * kMs);
  TimedFrame late;
  ASSERT_EQ(receive_within(*receiver, late, 1'000 * kMs), BusStatus::kOk);
  EXPECT_LT(late.t_ns, sent_ns + 20 * kMs) << "the time of reading, not of arrival";
}

TEST_F(SocketCanBusTest, ReceiveOverrunsAreCountedNotLost) {
  auto sender = open_filtered(0x140, kRangeMask);
  auto receiver = open_filtered(0x140, kRangeMask);
  const int tiny = 0;  // the kernel rounds up to its minimum: a handful of frames
  ASSERT_EQ(setsockopt(receiver->native_handle(), SOL_SOCKET, SO_RCVBUF, &tiny, sizeof tiny), 0);

  constexpr int kFlood = 200;
  std::uint64_t sent = 0;
  for (int i = 0; i < kFlood; ++i) {
    const CanFrame f = frame(0x141, 0, {static_cast<std::uint8_t>(i)});
    BusStatus s;
    while ((s = sender->send(f)) == BusStatus::kBufferFull) {
      RealTimeClock().sleep_until(monotonic_now_ns() + 1 * kMs);
    }
    ASSERT_EQ(s, BusStatus::kOk);
    ++sent;
  }
  RealTimeClock().sleep_until(monotonic_now_ns() + 20 * kMs);  // let the softirqs deliver

  std::uint64_t received = 0;
  TimedFrame got;
  while (receive_within(*receiver, got, 50 * kMs) == BusStatus::kOk) ++received;
  // The kernel reports drops with the next frame it queues: send one more.
  const CanFrame marker = frame(0x14F, 0, {0x55});
  ASSERT_EQ(sender->send(marker), BusStatus::kOk);
  ++sent;
  ASSERT_EQ(receive_within(*receiver, got, 1'000 * kMs), BusStatus::kOk);
  ++received;
  EXPECT_EQ(got.frame, marker);

  const BusStats stats = receiver->stats();
  EXPECT_GT(stats.rx_overruns, 0u) << "the flood should overflow a minimal receive buffer";
  EXPECT_LT(received, sent);
  EXPECT_EQ(received + stats.rx_overruns, sent) << "every frame is received or counted";
  EXPECT_EQ(stats.rx_frames, received);
}

TEST_F(SocketCanBusTest, ErrorFramesArriveWhenSubscribed) {
  auto subscribed = open_filtered(0x190, kRangeMask, error_frames(true));
  auto unsubscribed = open_filtered(0x190, kRangeMask, error_frames(false));
  can_err_mask_t mask = 0;
  socklen_t size = sizeof mask;
  ASSERT_EQ(getsockopt(subscribed->native_handle(), SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, &size),
            0);
  EXPECT_EQ(mask, CAN_ERR_MASK);
  ASSERT_EQ(
      getsockopt(unsubscribed->native_handle(), SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, &size), 0);
  EXPECT_EQ(mask, 0u);

  // vcan has no controller to raise error frames; a raw socket can inject one (SocketCanBus
  // refuses to: see its send()). Error frames bypass the id filters.
  const int raw = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  ASSERT_GE(raw, 0);
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = static_cast<int>(if_nametoindex(vcan_test::interface_name().c_str()));
  ASSERT_EQ(bind(raw, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0);
  can_frame error{};
  error.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL;
  error.len = CAN_ERR_DLC;
  error.data[1] = CAN_ERR_CRTL_RX_OVERFLOW;
  ASSERT_EQ(write(raw, &error, sizeof error), static_cast<ssize_t>(sizeof error));
  close(raw);

  TimedFrame got;
  ASSERT_EQ(receive_within(*subscribed, got, 1'000 * kMs), BusStatus::kOk);
  EXPECT_EQ(got.frame.flags, kFlagError);
  EXPECT_EQ(got.frame.id, static_cast<std::uint32_t>(CAN_ERR_CRTL));
  EXPECT_EQ(got.frame.len, CAN_ERR_DLC);
  EXPECT_EQ(got.frame.data[1], CAN_ERR_CRTL_RX_OVERFLOW);
  EXPECT_EQ(subscribed->stats().error_frames, 1u);
  EXPECT_EQ(subscribed->stats().rx_frames, 0u);
  EXPECT_EQ(receive_within(*unsubscribed, got, 50 * kMs), BusStatus::kTimeout);
}

TEST_F(SocketCanBusTest, ReceiveTimesOutAtTheDeadlineNotBefore) {
  auto bus = open_filtered(0x150, kRangeMask);
  TimedFrame none;
  for (const std::int64_t wait_ns : {1 * kMs, 20 * kMs, 50 * kMs}) {
    const std::int64_t deadline = monotonic_now_ns() + wait_ns;
    EXPECT_EQ(bus->receive(none, deadline), BusStatus::kTimeout);
    EXPECT_GE(monotonic_now_ns(), deadline);
  }
  // A deadline in the past polls once.
  const std::int64_t start = monotonic_now_ns();
  EXPECT_EQ(bus->receive(none, start - 1'000 * kMs), BusStatus::kTimeout);
  EXPECT_LT(monotonic_now_ns() - start, 100 * kMs);
  {
    // Signals interrupt ppoll; the wait resumes with the remaining time.
    const vcan_test::PeriodicSignal signal(2 * kMs);
    const std::int64_t deadline = monotonic_now_ns() + 40 * kMs;
    EXPECT_EQ(bus->receive(none, deadline), BusStatus::kTimeout);
    EXPECT_GE(monotonic_now_ns(), deadline);
    EXPECT_GT(vcan_test::PeriodicSignal::delivered(), 0);
  }
  EXPECT_EQ(bus->stats().io_errors, 0u);
}

TEST_F(SocketCanBusTest, InvalidFramesAreRefusedWithoutASyscall) {
  auto bus = open_filtered(0x160, kRangeMask);
  // Swap the socket for a pipe: any send() syscall would now fail with ENOTSOCK (kError).
  int pipe_fds[2];
  ASSERT_EQ(pipe(pipe_fds), 0);
  const int fd = bus->native_handle();
  const int saved = dup(fd);
  ASSERT_GE(saved, 0);
  ASSERT_GE(dup2(pipe_fds[1], fd), 0);

  CanFrame too_long = frame(0x161, 0, {});
  too_long.len = 9;
  const CanFrame wide_standard = frame(0x800, 0, {1});
  const CanFrame wide_extended = frame(0x20000000, kFlagExtended, {});
  const CanFrame error_frame = frame(CAN_ERR_BUSOFF, kFlagError, {});
  for (const CanFrame& f : {too_long, wide_standard, wide_extended, error_frame}) {
    EXPECT_EQ(bus->send(f), BusStatus::kInvalidFrame);
  }
  EXPECT_EQ(bus->stats().io_errors, 0u) << "an invalid frame reached the kernel";
  EXPECT_EQ(bus->stats().tx_frames, 0u);
  // The trick works: a valid frame does make the syscall, and it fails on the pipe.
  EXPECT_EQ(bus->send(frame(0x161, 0, {})), BusStatus::kError);
  EXPECT_EQ(bus->stats().io_errors, 1u);

  ASSERT_GE(dup2(saved, fd), 0);
  close(saved);
  close(pipe_fds[0]);
  close(pipe_fds[1]);
  EXPECT_EQ(bus->send(frame(0x161, 0, {})), BusStatus::kOk);
}

TEST_F(SocketCanBusTest, SendAndReceiveDoNotAllocate) {
  auto sender = open_filtered(0x170, kRangeMask);
  auto receiver = open_filtered(0x170, kRangeMask);
  TimedFrame got;
  const CanFrame f = frame(0x171, 0, {1, 2, 3, 4, 5, 6, 7, 8});
  ASSERT_EQ(sender->send(f), BusStatus::kOk);  // warm-up
  ASSERT_EQ(receive_within(*receiver, got, 1'000 * kMs), BusStatus::kOk);
  const long before = zenith::testing::allocation_count();
  int received = 0;
  for (int i = 0; i < 100; ++i) {
    if (sender->send(f) != BusStatus::kOk) continue;
    if (receiver->receive(got, monotonic_now_ns() + 1'000 * kMs) == BusStatus::kOk) ++received;
    receiver->receive(got, 0);  // the timeout path too
    (void)sender->stats();
  }
  EXPECT_EQ(zenith::testing::allocation_count(), before);
  EXPECT_EQ(received, 100);
}

TEST_F(SocketCanBusTest, OpenBusThroughTheFactory) {
  std::unique_ptr<Bus> bus = open_socketcan(vcan_test::interface_name(), {});
  EXPECT_EQ(bus->uri(), "socketcan:" + vcan_test::interface_name());
  const std::int64_t now = bus->clock().now_ns();
  EXPECT_GT(now, 0);
  EXPECT_EQ(bus->clock().sleep_until(now), BusStatus::kOk);
}

}  // namespace
}  // namespace zenith::can
