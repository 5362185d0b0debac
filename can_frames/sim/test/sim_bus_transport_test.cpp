// The built-in bus over its shared-memory transport, end to end: a full ring is counted and
// deterministic, killed clients and a killed daemon never leave anybody waiting, real-time
// frames arrive no earlier than their end of transmission, virtual time stays deterministic.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "can_frames/bus/real_time_clock.hpp"
#include "can_frames/sim/daemon_process.hpp"
#include "can_frames/sim/frame_timing.hpp"
#include "can_frames/sim/sim_bus.hpp"

namespace zenith::can::sim {
namespace {

constexpr std::int64_t kMs = 1'000'000;

struct TestDaemon : DaemonProcess {
  explicit TestDaemon(bool virtual_time) : DaemonProcess(ZENITH_CANBUS_PATH, virtual_time) {}
};

CanFrame frame(std::uint32_t id, std::uint8_t len, std::uint8_t fill) {
  CanFrame f;
  f.id = id;
  f.len = len;
  f.data.fill(fill);
  return f;
}

BusOptions named(const char* name) {
  BusOptions o;
  o.client_name = name;
  return o;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// One participant sends far more than its ring holds at one instant: the surplus is refused
// and counted, the same number every run, and everything accepted is delivered.
int burst_accepted() {
  TestDaemon daemon(true);
  SimBusControl control(daemon.socket_path());
  SimBus tx(daemon.socket_path(), named("tx")), rx(daemon.socket_path(), named("rx"));
  control.start(2);
  int ok = 0, full = 0;
  std::thread t([&] {
    for (int i = 0; i < 5000; ++i) {
      const BusStatus s = tx.send(frame(0x300, 8, static_cast<std::uint8_t>(i)));
      if (s == BusStatus::kOk) ++ok;
      if (s == BusStatus::kBufferFull) ++full;
    }
    tx.clock().sleep_until(2000 * kMs);  // the BLOCK still fits: room is reserved for it
  });
  int received = 0;
  TimedFrame f;
  while (rx.receive(f, 1000 * kMs) == BusStatus::kOk) ++received;
  rx.clock().sleep_until(2000 * kMs);
  t.join();
  EXPECT_EQ(ok + full, 5000);
  EXPECT_GT(full, 0);
  EXPECT_EQ(tx.stats().tx_dropped, static_cast<std::uint64_t>(full));
  EXPECT_EQ(tx.stats().tx_frames, static_cast<std::uint64_t>(ok));
  EXPECT_EQ(received, ok);
  return ok;
}

TEST(SimBusTransport, AFullRingIsCountedAndTheSameEveryRun) {
  const int first = burst_accepted();
  EXPECT_GT(first, 1000);
  EXPECT_EQ(burst_accepted(), first);
}

// A participant in a hot virtual-time loop (the daemon spinning on it, likely a preferred
// spinner) is killed at a random moment; the other participant must run to its end.
TEST(SimBusTransport, AParticipantKilledInAHotLoopNeverBlocksOthers) {
  for (int attempt = 0; attempt < 3; ++attempt) {
    TestDaemon daemon(true);
    SimBusControl control(daemon.socket_path());
    const pid_t child = ::fork();
    if (child == 0) {
      SimBus doomed(daemon.socket_path(), named("doomed"));
      for (std::int64_t t = 1;; ++t) {
        doomed.send(frame(0x100, 2, 1));
        if (doomed.clock().sleep_until(t * kMs / 2) != BusStatus::kOk) break;
      }
      ::_exit(0);
    }
    SimBus a(daemon.socket_path(), named("a"));
    control.start(2);
    std::thread killer([&] {
      ::usleep(static_cast<useconds_t>(20'000 + attempt * 37'000));
      ::kill(child, SIGKILL);
    });
    const auto start = std::chrono::steady_clock::now();
    TimedFrame f;
    for (std::int64_t t = 1; t <= 4000; ++t) {
      ASSERT_EQ(a.clock().sleep_until(t * kMs), BusStatus::kOk);
      while (a.receive(f, t * kMs) == BusStatus::kOk) {
      }
    }
    EXPECT_EQ(a.clock().now_ns(), 4000 * kMs);
    EXPECT_LT(seconds_since(start), 30.0);
    killer.join();
    ::waitpid(child, nullptr, 0);
  }
}

TEST(SimBusTransport, AKilledReceiverNeverBlocksOthersInRealTime) {
  TestDaemon daemon(false);
  const pid_t child = ::fork();
  if (child == 0) {
    SimBus doomed(daemon.socket_path(), named("doomed"));
    TimedFrame f;
    for (;;) doomed.receive(f, doomed.clock().now_ns() + 1000 * kMs);
  }
  SimBus tx(daemon.socket_path(), named("tx")), rx(daemon.socket_path(), named("rx"));
  ::usleep(50'000);
  int received = 0;
  TimedFrame f;
  for (int i = 0; i < 400; ++i) {
    if (i == 100) ::kill(child, SIGKILL);
    ASSERT_EQ(tx.send(frame(0x181, 4, static_cast<std::uint8_t>(i))), BusStatus::kOk);
    ASSERT_EQ(rx.receive(f, rx.clock().now_ns() + 2000 * kMs), BusStatus::kOk) << i;
    EXPECT_EQ(f.frame.data[0], static_cast<std::uint8_t>(i));
    ++received;
  }
  EXPECT_EQ(received, 400);
  ::waitpid(child, nullptr, 0);
}

TEST(SimBusTransport, ClientsLearnThatTheDaemonDied) {
  for (const bool virtual_time : {true, false}) {
    TestDaemon daemon(virtual_time);
    SimBusControl control(daemon.socket_path());
    SimBus a(daemon.socket_path(), named("a"));
    control.start(2);  // virtual time: a second participant never comes, so time stands still
    std::thread killer([&] {
      ::usleep(100'000);
      ::kill(daemon.pid(), SIGKILL);
    });
    const auto start = std::chrono::steady_clock::now();
    TimedFrame f;
    const BusStatus s = virtual_time ? a.clock().sleep_until(1'000'000 * kMs)
                                     : a.receive(f, a.clock().now_ns() + 20'000 * kMs);
    EXPECT_EQ(s, BusStatus::kClosed) << (virtual_time ? "virtual" : "real");
    EXPECT_LT(seconds_since(start), 3.0);
    killer.join();
    EXPECT_EQ(a.send(frame(0x100, 1, 1)), BusStatus::kClosed);
  }
}

// Real time: frames sent back to back leave one after the other, each delivered no earlier
// than its end of transmission counted from when it was sent.
TEST(SimBusTransport, RealTimeDeliveryIsAtTheEndOfTransmission) {
  TestDaemon daemon(false);
  SimBus tx(daemon.socket_path(), named("tx")), rx(daemon.socket_path(), named("rx"));
  const CanFrame f8 = frame(0x281, 8, 0x55);
  const std::int64_t wire = bits_to_ns(frame_bits(f8), 1'000'000);
  for (int round = 0; round < 20; ++round) {
    const std::int64_t t0 = monotonic_now_ns();
    for (int i = 0; i < 3; ++i) ASSERT_EQ(tx.send(f8), BusStatus::kOk);
    for (int i = 0; i < 3; ++i) {
      TimedFrame got;
      ASSERT_EQ(rx.receive(got, t0 + 2000 * kMs), BusStatus::kOk);
      EXPECT_GE(got.t_ns, t0 + (i + 1) * wire) << "frame " << i << " came before its end";
      EXPECT_LT(got.t_ns, t0 + 200 * kMs);
      EXPECT_GE(rx.clock().now_ns(), got.t_ns);
    }
    tx.clock().sleep_until(t0 + 2 * kMs);
  }
}

// Real time: the daemon hands a frame over as it starts; the receiver keeps it until its end
// of transmission. At 10 kbit/s an 8-byte frame is on the wire for over 10 ms: a receive that
// ends before that times out, the next one gets the frame, stamped with its end.
TEST(SimBusTransport, AFrameOnTheWireIsNotReceivedBeforeItsEnd) {
  DaemonProcess daemon(ZENITH_CANBUS_PATH, false, {"--bitrate", "10000"});
  SimBus tx(daemon.socket_path(), named("tx")), rx(daemon.socket_path(), named("rx"));
  const CanFrame f8 = frame(0x281, 8, 0x55);
  const std::int64_t wire = bits_to_ns(frame_bits(f8), 10'000);
  ASSERT_GT(wire, 10 * kMs);
  const std::int64_t t0 = monotonic_now_ns();
  ASSERT_EQ(tx.send(f8), BusStatus::kOk);
  TimedFrame got;
  EXPECT_EQ(rx.receive(got, t0 + wire / 2), BusStatus::kTimeout);
  ASSERT_EQ(rx.receive(got, t0 + 2000 * kMs), BusStatus::kOk);
  EXPECT_EQ(got.frame, f8);
  EXPECT_GE(got.t_ns, t0 + wire);
  EXPECT_GE(rx.clock().now_ns(), got.t_ns);
  EXPECT_EQ(rx.stats().rx_frames, 1u);
}

// A delayed frame that comes due during a bus-off is lost like any frame sent then; time
// must go on (it used to stand still at the frame's ready time, the daemon spinning).
TEST(SimBusTransport, ADelayedFrameDueDuringBusOffIsLostAndTimeGoesOn) {
  TestDaemon daemon(true);
  SimBusControl control(daemon.socket_path());
  SimBus tx(daemon.socket_path(), named("tx")), rx(daemon.socket_path(), named("rx"));
  FaultRule delay{};
  delay.action = FaultAction::kDelay;
  delay.filter_id = 0x182;
  delay.filter_mask = 0x7FF;
  delay.value = 5 * kMs;
  control.add_fault(delay);
  FaultRule off{};
  off.action = FaultAction::kBusOff;
  off.start_ns = 2 * kMs;
  off.end_ns = 10 * kMs;
  control.add_fault(off);
  control.start(2);
  std::thread t([&] {
    tx.send(frame(0x182, 1, 2));  // held until 5 ms, inside the bus-off
    tx.clock().sleep_until(20 * kMs);
    tx.send(frame(0x183, 1, 3));
    tx.clock().sleep_until(50 * kMs);
  });
  TimedFrame f;
  ASSERT_EQ(rx.receive(f, 40 * kMs), BusStatus::kOk);
  EXPECT_EQ(f.frame.id, 0x183u) << "the delayed frame was lost to the bus-off";
  EXPECT_EQ(rx.receive(f, 40 * kMs), BusStatus::kTimeout);
  rx.clock().sleep_until(50 * kMs);
  t.join();
  EXPECT_EQ(control.statistics().dropped, 1u);
}

// The bench's schedule with three participants (controller, drives, encoders) and an
// observer, twice: the same frames and timestamps, bit for bit.
std::vector<TimedFrame> bench_schedule() {
  TestDaemon daemon(true);
  SimBusControl control(daemon.socket_path());
  SimBus acu(daemon.socket_path(), named("acu")), drives(daemon.socket_path(), named("drives")),
      encoders(daemon.socket_path(), named("encoders")),
      monitor(daemon.socket_path(), named("monitor"), true);
  const CanFilter sync_only[] = {{0x080, 0x7FF}};
  drives.set_wake_filters(sync_only);
  control.start(3);
  const std::int64_t end = 300 * kMs;
  std::thread t_drives([&] {
    TimedFrame f;
    while (drives.clock().now_ns() < end) {
      if (drives.receive(f, end) != BusStatus::kOk || f.frame.id != 0x080) continue;
      for (std::uint32_t n = 1; n <= 3; ++n) {
        drives.send(frame(0x180 + n, 6, f.frame.data[0]));
        drives.send(frame(0x280 + n, 8, static_cast<std::uint8_t>(n)));
      }
    }
    drives.clock().sleep_until(end + 10 * kMs);
  });
  std::thread t_encoders([&] {
    for (std::int64_t t = 3 * kMs; t < end; t += 10 * kMs) {
      encoders.clock().sleep_until(t);
      for (std::uint32_t n = 1; n <= 3; ++n)
        encoders.send(frame(0x190 + n, 4, static_cast<std::uint8_t>(t / kMs)));
    }
    encoders.clock().sleep_until(end + 10 * kMs);
  });
  std::uint8_t counter = 1;
  for (std::int64_t t = 0; t < end; t += 10 * kMs) {
    acu.clock().sleep_until(t);
    TimedFrame f;
    while (acu.receive(f, t) == BusStatus::kOk) {
    }
    acu.send(frame(0x080, 1, counter));
    counter = static_cast<std::uint8_t>(counter % 240 + 1);
    for (std::uint32_t n = 1; n <= 3; ++n) acu.send(frame(0x200 + n, 6, counter));
  }
  acu.clock().sleep_until(end + 10 * kMs);
  t_drives.join();
  t_encoders.join();
  std::vector<TimedFrame> log;
  TimedFrame f;
  while (monitor.receive(f, monitor.clock().now_ns() + 200 * kMs) == BusStatus::kOk)
    log.push_back(f);
  return log;
}

TEST(SimBusTransport, TheBenchScheduleIsDeterministic) {
  const auto first = bench_schedule();
  const auto second = bench_schedule();
  ASSERT_EQ(first.size(), 30u * 13u);
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i].frame, second[i].frame) << i;
    EXPECT_EQ(first[i].t_ns, second[i].t_ns) << i;
  }
}

}  // namespace
}  // namespace zenith::can::sim
