// Multi-process tests of the built-in bus: a real zenith-canbus process, clients in threads
// (and, for the dying-client test, in a child process).
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <thread>
#include <vector>

#include "can_frames/sim/daemon_process.hpp"
#include "can_frames/sim/frame_timing.hpp"
#include "can_frames/sim/sim_bus.hpp"

namespace zenith::can::sim {
namespace {

// The daemon under test, started fresh for each test.
struct TestDaemon : DaemonProcess {
  explicit TestDaemon(bool virtual_time) : DaemonProcess(ZENITH_CANBUS_PATH, virtual_time) {}
};
constexpr std::int64_t kMs = 1'000'000;

CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  f.len = static_cast<std::uint8_t>(bytes.size());
  std::copy(bytes.begin(), bytes.end(), f.data.begin());
  return f;
}

BusOptions named(const char* name, bool own = false) {
  BusOptions o;
  o.client_name = name;
  o.receive_own_frames = own;
  return o;
}

std::int64_t real_deadline(SimBus& bus, std::int64_t ms) { return bus.clock().now_ns() + ms * kMs; }

TEST(SimBus, BroadcastsToEveryOtherNodeInRealTime) {
  TestDaemon daemon(false);
  SimBus a(daemon.socket_path(), named("a")), b(daemon.socket_path(), named("b")),
      c(daemon.socket_path(), named("c", true));
  ASSERT_FALSE(a.virtual_time());
  EXPECT_FALSE(in_virtual_time(a));
  ASSERT_EQ(c.send(frame(0x185, {1, 2, 3, 4})), BusStatus::kOk);
  TimedFrame got;
  ASSERT_EQ(a.receive(got, real_deadline(a, 2000)), BusStatus::kOk);
  EXPECT_EQ(got.frame, frame(0x185, {1, 2, 3, 4}));
  EXPECT_FALSE(got.own);
  const std::int64_t seen_by_a_ns = got.t_ns;
  ASSERT_EQ(b.receive(got, real_deadline(b, 2000)), BusStatus::kOk);
  EXPECT_EQ(got.frame.id, 0x185u);
  EXPECT_FALSE(got.own);
  ASSERT_EQ(c.receive(got, real_deadline(c, 2000)), BusStatus::kOk) << "own echo requested";
  EXPECT_TRUE(got.own) << "the echo is marked as the sender's own frame";
  EXPECT_EQ(got.t_ns, seen_by_a_ns) << "the echo carries the frame's time on the bus";
  // a did not ask for its own frames.
  ASSERT_EQ(a.send(frame(0x200, {9})), BusStatus::kOk);
  ASSERT_EQ(b.receive(got, real_deadline(b, 2000)), BusStatus::kOk);
  EXPECT_EQ(a.receive(got, real_deadline(a, 50)), BusStatus::kTimeout);
  EXPECT_EQ(a.stats().tx_frames, 1u);
  EXPECT_EQ(b.stats().rx_frames, 2u);
}

TEST(SimBus, FiltersSelectIdentifiers) {
  TestDaemon daemon(false);
  SimBus tx(daemon.socket_path(), named("tx")), rx(daemon.socket_path(), named("rx"));
  const CanFilter only_encoders[] = {{0x180, 0x780}};  // 0x180..0x1FF
  ASSERT_EQ(rx.set_filters(only_encoders), BusStatus::kOk);
  for (std::uint32_t id : {0x080u, 0x191u, 0x201u, 0x192u, 0x701u}) tx.send(frame(id, {0}));
  std::vector<std::uint32_t> ids;
  TimedFrame got;
  while (rx.receive(got, real_deadline(rx, 300)) == BusStatus::kOk) ids.push_back(got.frame.id);
  EXPECT_EQ(ids, (std::vector<std::uint32_t>{0x191, 0x192}));
}

TEST(SimBus, FiltersGivenAtOpenApplyFromTheFirstFrame) {
  TestDaemon daemon(false);
  BusOptions only_sync = named("rx");
  only_sync.filters = {{0x080, 0x7FF}};
  auto rx = open_bus(daemon.uri(), only_sync);
  SimBus tx(daemon.socket_path(), named("tx"));
  tx.send(frame(0x191, {1}));
  tx.send(frame(0x080, {2}));
  TimedFrame got;
  ASSERT_EQ(rx->receive(got, rx->clock().now_ns() + 2000 * kMs), BusStatus::kOk);
  EXPECT_EQ(got.frame.id, 0x080u);
}

TEST(SimBus, InvalidFramesAreRefusedAtTheClient) {
  TestDaemon daemon(false);
  SimBus a(daemon.socket_path(), named("a"));
  CanFrame bad = frame(0x800, {1});
  EXPECT_EQ(a.send(bad), BusStatus::kInvalidFrame);
  bad = frame(0x100, {});
  bad.len = 9;
  EXPECT_EQ(a.send(bad), BusStatus::kInvalidFrame);
  EXPECT_EQ(a.stats().tx_frames, 0u);
}

TEST(SimBus, OpenErrorsNameThePath) {
  try {
    SimBus a("/tmp/zenith-no-such-dir/bus.sock", named("a"));
    FAIL() << "expected BusError";
  } catch (const BusError& e) {
    EXPECT_NE(std::string(e.what()).find("no built-in bus running there"), std::string::npos)
        << e.what();
  }
}

// Virtual time: frames queued at the same instant go out in identifier order, back to back,
// each taking exactly its bit time.
TEST(SimBusVirtualTime, ArbitrationOrderAndExactBitTiming) {
  TestDaemon daemon(true);
  SimBusControl control(daemon.socket_path());
  SimBus a(daemon.socket_path(), named("a")), b(daemon.socket_path(), named("b")),
      rx(daemon.socket_path(), named("rx"));
  ASSERT_TRUE(rx.virtual_time());
  EXPECT_TRUE(in_virtual_time(rx));
  control.start(3);
  const CanFrame f300 = frame(0x300, {1, 2}), f100 = frame(0x100, {3}), f200 = frame(0x200, {});
  std::thread ta([&] {
    a.send(f300);
    a.send(f100);
    a.clock().sleep_until(100 * kMs);
  });
  std::thread tb([&] {
    b.send(f200);
    b.clock().sleep_until(100 * kMs);
  });
  std::vector<TimedFrame> got;
  TimedFrame f;
  while (rx.receive(f, 50 * kMs) == BusStatus::kOk) got.push_back(f);
  EXPECT_EQ(rx.clock().now_ns(), 50 * kMs) << "the receive timed out at its deadline";
  // A participant holds virtual time until it blocks again or leaves: keep blocking.
  rx.clock().sleep_until(100 * kMs);
  ta.join();
  tb.join();
  ASSERT_EQ(got.size(), 3u);
  // a's queue is FIFO (0x300 before 0x100), so b's 0x200 beats a's head 0x300 first, then
  // 0x300, then 0x100: per-node order is kept, arbitration is among the heads.
  EXPECT_EQ(got[0].frame.id, 0x200u);
  EXPECT_EQ(got[1].frame.id, 0x300u);
  EXPECT_EQ(got[2].frame.id, 0x100u);
  const std::int64_t t0 = bits_to_ns(frame_bits(f200), 1'000'000);
  EXPECT_EQ(got[0].t_ns, t0);
  EXPECT_EQ(got[1].t_ns, t0 + bits_to_ns(frame_bits(f300), 1'000'000));
  EXPECT_EQ(got[2].t_ns, got[1].t_ns + bits_to_ns(frame_bits(f100), 1'000'000));
}

// The controller stamps its telemetry with its SYNC's time on the bus from the echo.
TEST(SimBusVirtualTime, TheSendersEchoIsMarkedOwnAndStampedWithItsEndOfTransmission) {
  TestDaemon daemon(true);
  SimBusControl control(daemon.socket_path());
  SimBus master(daemon.socket_path(), named("master", true)),
      node(daemon.socket_path(), named("node"));
  control.start(2);
  const CanFrame sync = frame(0x080, {});
  std::thread tn([&] {
    node.clock().sleep_until(1 * kMs);
    node.send(frame(0x181, {7}));
    node.clock().sleep_until(100 * kMs);
  });
  ASSERT_EQ(master.send(sync), BusStatus::kOk);
  std::vector<TimedFrame> got;
  TimedFrame f;
  while (master.receive(f, 50 * kMs) == BusStatus::kOk) got.push_back(f);
  master.clock().sleep_until(100 * kMs);
  tn.join();
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].frame, sync);
  EXPECT_TRUE(got[0].own);
  EXPECT_EQ(got[0].t_ns, bits_to_ns(frame_bits(sync), 1'000'000));
  EXPECT_EQ(got[1].frame.id, 0x181u);
  EXPECT_FALSE(got[1].own);
}

TEST(SimBusVirtualTime, SleepUntilAdvancesExactlyAndQueuesFrames) {
  TestDaemon daemon(true);
  SimBusControl control(daemon.socket_path());
  SimBus a(daemon.socket_path(), named("a")), b(daemon.socket_path(), named("b"));
  control.start(2);
  std::thread ta([&] {
    for (int k = 1; k <= 5; ++k) {
      a.clock().sleep_until(k * 10 * kMs);
      a.send(frame(0x080, {static_cast<std::uint8_t>(k)}));
    }
    a.clock().sleep_until(1000 * kMs);
  });
  // b sleeps through all five frames, then finds them queued with their own timestamps.
  ASSERT_EQ(b.clock().sleep_until(100 * kMs), BusStatus::kOk);
  EXPECT_EQ(b.clock().now_ns(), 100 * kMs);
  for (int k = 1; k <= 5; ++k) {
    TimedFrame f;
    ASSERT_EQ(b.receive(f, 100 * kMs), BusStatus::kOk);
    EXPECT_EQ(f.frame.data[0], k);
    EXPECT_EQ(f.t_ns,
              k * 10 * kMs +
                  bits_to_ns(frame_bits(frame(0x080, {static_cast<std::uint8_t>(k)})), 1'000'000));
  }
  b.clock().sleep_until(1000 * kMs);
  ta.join();
}

// The bench's schedule in miniature: the same frames and timestamps, bit for bit, every run.
// `yielding`: whether the participants' waits yield (virtual time on one CPU).
std::vector<TimedFrame> run_schedule(bool* yielding = nullptr) {
  TestDaemon daemon(true);
  SimBusControl control(daemon.socket_path());
  SimBus master(daemon.socket_path(), named("master")), slave(daemon.socket_path(), named("slave")),
      monitor(daemon.socket_path(), named("monitor"), true);
  if (yielding != nullptr)
    *yielding = master.yields_while_waiting() && slave.yields_while_waiting();
  EXPECT_FALSE(monitor.yields_while_waiting()) << "an observer holds nobody up";
  control.start(2);
  const std::int64_t end = 200 * kMs;
  std::thread t_master([&] {
    std::uint8_t counter = 1;
    for (std::int64_t t = 10 * kMs; t < end; t += 10 * kMs) {
      master.clock().sleep_until(t);
      master.send(frame(0x080, {counter}));
      counter = static_cast<std::uint8_t>(counter % 240 + 1);
      TimedFrame f;
      // Read the slave's answers until shortly before the next cycle.
      while (master.receive(f, t + 9 * kMs) == BusStatus::kOk) {
      }
    }
    master.clock().sleep_until(end + 10 * kMs);
  });
  std::thread t_slave([&] {
    TimedFrame f;
    while (slave.clock().now_ns() < end) {
      if (slave.receive(f, end) != BusStatus::kOk) continue;
      if (f.frame.id != 0x080) continue;
      for (std::uint32_t node : {1u, 2u, 3u}) {
        slave.send(frame(0x180 + node, {f.frame.data[0], static_cast<std::uint8_t>(node), 0, 0}));
        slave.send(frame(0x190 + node, {static_cast<std::uint8_t>(node * 7), 1, 2, 3, 4, 5, 6, 7}));
      }
    }
    slave.clock().sleep_until(end + 10 * kMs);
  });
  std::vector<TimedFrame> log;
  // The observer records everything; stop when the participants have ended (their sleep ends
  // at end + 10 ms) and the daemon has nothing more for us.
  t_master.join();
  t_slave.join();
  TimedFrame f;
  while (monitor.receive(f, monitor.clock().now_ns() + 200 * kMs) == BusStatus::kOk)
    log.push_back(f);
  return log;
}

TEST(SimBusVirtualTime, RunsAreDeterministic) {
  const auto first = run_schedule();
  const auto second = run_schedule();
  ASSERT_EQ(first.size(), second.size());
  ASSERT_EQ(first.size(), 19u * 7u);
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i].frame, second[i].frame) << i;
    EXPECT_EQ(first[i].t_ns, second[i].t_ns) << i;
  }
}

// Confined to one CPU, the participants take turns by yielding it to each other
// (yields_while_waiting); the run is the same, frame for frame.
TEST(SimBusVirtualTime, OnOneCpuTheParticipantsYieldAndTheRunIsTheSame) {
  cpu_set_t all;
  CPU_ZERO(&all);
  ASSERT_EQ(sched_getaffinity(0, sizeof(all), &all), 0);
  bool yielding = true;
  const auto spread = run_schedule(&yielding);
  if (CPU_COUNT(&all) > 1) {
    EXPECT_FALSE(yielding) << "on several CPUs the waits do not yield";
  }
  cpu_set_t one;
  CPU_ZERO(&one);
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (CPU_ISSET(c, &all)) {
      CPU_SET(c, &one);
      break;
    }
  }
  // The daemon and the participants' threads are started after this, and inherit it.
  ASSERT_EQ(sched_setaffinity(0, sizeof(one), &one), 0);
  yielding = false;
  const auto pinned = run_schedule(&yielding);
  sched_setaffinity(0, sizeof(all), &all);
  EXPECT_TRUE(yielding);
  ASSERT_EQ(pinned.size(), spread.size());
  for (std::size_t i = 0; i < pinned.size(); ++i) {
    EXPECT_EQ(pinned[i].frame, spread[i].frame) << i;
    EXPECT_EQ(pinned[i].t_ns, spread[i].t_ns) << i;
  }
}

// A node woken by SYNC only: the targets queue without waking it and come out first, in order,
// when the SYNC arrives; its clock then stands at the SYNC's time.
TEST(SimBusVirtualTime, WakeFiltersQueueOtherFramesWithoutWaking) {
  TestDaemon daemon(true);
  SimBusControl control(daemon.socket_path());
  SimBus acu(daemon.socket_path(), named("acu")), plant(daemon.socket_path(), named("plant"));
  const CanFilter sync_only[] = {{0x080, 0x7FF}};
  ASSERT_EQ(plant.set_wake_filters(sync_only), BusStatus::kOk);
  control.start(2);
  std::thread t([&] {
    acu.send(frame(0x201, {1}));
    acu.send(frame(0x202, {2}));
    acu.clock().sleep_until(5 * kMs);
    acu.send(frame(0x080, {1}));
    acu.clock().sleep_until(20 * kMs);
  });
  TimedFrame f;
  ASSERT_EQ(plant.receive(f, 10 * kMs), BusStatus::kOk);
  EXPECT_EQ(f.frame.id, 0x201u);
  EXPECT_LT(f.t_ns, 1 * kMs);
  EXPECT_GT(plant.clock().now_ns(), 5 * kMs) << "woken by the SYNC, not by the first target";
  ASSERT_EQ(plant.receive(f, 10 * kMs), BusStatus::kOk);
  EXPECT_EQ(f.frame.id, 0x202u);
  ASSERT_EQ(plant.receive(f, 10 * kMs), BusStatus::kOk);
  EXPECT_EQ(f.frame.id, 0x080u);
  EXPECT_EQ(plant.receive(f, 10 * kMs), BusStatus::kTimeout);
  plant.clock().sleep_until(20 * kMs);
  t.join();
}

// Quiet frames: a heartbeat saying operational queues though the wake filters take heartbeats;
// one saying pre-operational, of the same identifier, wakes. The quiet one comes out first,
// with its own time.
TEST(SimBusVirtualTime, QuietFramesQueueEvenWhenAWakeFilterMatches) {
  TestDaemon daemon(true);
  SimBusControl control(daemon.socket_path());
  SimBus acu(daemon.socket_path(), named("acu")), drive(daemon.socket_path(), named("drive"));
  const CanFilter heartbeats[] = {{0x700, 0x780}};
  const QuietFrame operational[] = {{0x700, 0x780, 1, 0x05}};
  ASSERT_EQ(acu.set_wake_filters(heartbeats, operational), BusStatus::kOk);
  control.start(2);
  std::thread t([&] {
    drive.send(frame(0x701, {0x05}));
    drive.clock().sleep_until(3 * kMs);
    drive.send(frame(0x701, {0x05, 0x00}));  // another length: not quiet
    drive.clock().sleep_until(6 * kMs);
    drive.send(frame(0x701, {0x7F}));
    drive.clock().sleep_until(20 * kMs);
  });
  TimedFrame f;
  ASSERT_EQ(acu.receive(f, 10 * kMs), BusStatus::kOk);
  EXPECT_EQ(f.frame.data[0], 0x05);
  EXPECT_LT(f.t_ns, 1 * kMs);
  EXPECT_GT(acu.clock().now_ns(), 3 * kMs) << "woken by the two-byte frame, not the first";
  EXPECT_LT(acu.clock().now_ns(), 4 * kMs);
  ASSERT_EQ(acu.receive(f, 10 * kMs), BusStatus::kOk);
  EXPECT_EQ(f.frame.len, 2);
  ASSERT_EQ(acu.receive(f, 10 * kMs), BusStatus::kOk);
  EXPECT_EQ(f.frame.data[0], 0x7F);
  EXPECT_GT(acu.clock().now_ns(), 6 * kMs);
  EXPECT_LT(acu.clock().now_ns(), 7 * kMs) << "a heartbeat of another state wakes";
  // Setting the wake filters again without quiet frames ends them.
  ASSERT_EQ(acu.set_wake_filters(heartbeats), BusStatus::kOk);
  const QuietFrame too_many[kMaxQuietFrames + 1] = {};
  EXPECT_EQ(acu.set_wake_filters(heartbeats, too_many), BusStatus::kInvalidFrame);
  acu.clock().sleep_until(20 * kMs);
  t.join();
}

// A recorder that no frame wakes and whose deadline lies far ahead still loses nothing: the bus
// wakes it when its queue (8192 frames) is half full. Twenty thousand frames, one every 200 µs;
// the recorder's clock shows it was woken early, and so is a sleep_until (which sleeps on).
TEST(SimBusVirtualTime, AQueueHalfFullWakesARecorderThatFramesDoNot) {
  TestDaemon daemon(true);
  SimBusControl control(daemon.socket_path());
  SimBus sender(daemon.socket_path(), named("sender")), rec(daemon.socket_path(), named("rec"));
  const CanFilter none[] = {{0x800, 0x1FFFFFFF}};  // no 11-bit identifier matches
  ASSERT_EQ(rec.set_wake_filters(none), BusStatus::kOk);
  control.start(2);
  constexpr int kFrames = 20000;
  constexpr std::int64_t kEnd = kFrames * 200'000LL + 10 * kMs;
  std::thread t([&] {
    for (int i = 0; i < kFrames; ++i) {
      sender.clock().sleep_until(static_cast<std::int64_t>(i) * 200'000);
      EXPECT_EQ(sender.send(frame(0x300, {static_cast<std::uint8_t>(i)})), BusStatus::kOk);
    }
    sender.clock().sleep_until(kEnd + kMs);
  });
  int got = 0;
  std::int64_t first_return_ns = -1;
  TimedFrame f;
  while (rec.receive(f, kEnd) == BusStatus::kOk) {
    if (first_return_ns < 0) first_return_ns = rec.clock().now_ns();
    EXPECT_EQ(f.frame.data[0], static_cast<std::uint8_t>(got)) << "frame " << got;
    ++got;
  }
  EXPECT_EQ(got, kFrames);
  EXPECT_EQ(rec.stats().rx_overruns, 0u);
  EXPECT_GT(first_return_ns, 0);
  EXPECT_LT(first_return_ns, kEnd / 2) << "woken by its queue, long before its deadline";
  EXPECT_EQ(rec.clock().now_ns(), kEnd);
  rec.clock().sleep_until(kEnd + kMs);  // meet the sender there, then both go
  t.join();
}

TEST(SimBusVirtualTime, ADyingClientLeavesTheBarrier) {
  TestDaemon daemon(true);
  SimBusControl control(daemon.socket_path());
  const pid_t child = ::fork();
  if (child == 0) {
    // A participant that connects and then hangs forever without blocking through the API.
    SimBus doomed(daemon.socket_path(), named("doomed"));
    ::pause();
    ::_exit(0);
  }
  SimBus a(daemon.socket_path(), named("a"));
  control.start(2);
  // Time cannot advance while the doomed client "runs"; kill it and time must move on.
  std::thread killer([&] {
    ::usleep(200'000);
    ::kill(child, SIGKILL);
  });
  ASSERT_EQ(a.clock().sleep_until(5 * kMs), BusStatus::kOk);
  EXPECT_EQ(a.clock().now_ns(), 5 * kMs);
  killer.join();
  ::waitpid(child, nullptr, 0);
}

TEST(SimBusVirtualTime, FaultsDropDelayCorruptAndBusOff) {
  TestDaemon daemon(true);
  SimBusControl control(daemon.socket_path());
  SimBus tx(daemon.socket_path(), named("tx")), rx(daemon.socket_path(), named("rx"));
  FaultRule drop{};
  drop.action = FaultAction::kDrop;
  drop.filter_id = 0x181;
  drop.filter_mask = 0x7FF;
  control.add_fault(drop);
  FaultRule delay{};
  delay.action = FaultAction::kDelay;
  delay.filter_id = 0x182;
  delay.filter_mask = 0x7FF;
  delay.value = 3 * kMs;
  control.add_fault(delay);
  FaultRule corrupt{};
  corrupt.action = FaultAction::kCorrupt;
  corrupt.filter_id = 0x183;
  corrupt.filter_mask = 0x7FF;
  corrupt.byte_index = 1;
  corrupt.value = 0xFF;
  control.add_fault(corrupt);
  FaultRule off{};
  off.action = FaultAction::kBusOff;
  off.start_ns = 20 * kMs;
  off.end_ns = 30 * kMs;
  control.add_fault(off);
  control.start(2);
  std::thread t([&] {
    tx.send(frame(0x181, {1}));
    tx.send(frame(0x182, {2}));
    tx.send(frame(0x183, {3, 0x0F}));
    tx.send(frame(0x184, {4}));
    tx.clock().sleep_until(25 * kMs);  // inside the bus-off interval
    tx.send(frame(0x185, {5}));
    tx.clock().sleep_until(35 * kMs);
    tx.send(frame(0x186, {6}));
    tx.clock().sleep_until(100 * kMs);
  });
  std::vector<TimedFrame> got;
  TimedFrame f;
  while (rx.receive(f, 90 * kMs) == BusStatus::kOk) got.push_back(f);
  rx.clock().sleep_until(100 * kMs);
  t.join();
  ASSERT_EQ(got.size(), 4u);
  EXPECT_EQ(got[0].frame.data[1], 0x0F ^ 0xFF);  // 0x183 corrupted (0x181 dropped, 0x182 held)
  EXPECT_EQ(got[0].frame.id, 0x183u);
  EXPECT_EQ(got[1].frame.id, 0x184u);
  EXPECT_EQ(got[2].frame.id, 0x182u);
  EXPECT_GE(got[2].t_ns, 3 * kMs);
  EXPECT_EQ(got[3].frame.id, 0x186u);  // 0x185 was lost to the bus-off
  const SimBusStatistics stats = control.statistics();
  EXPECT_EQ(stats.dropped, 2u);  // 0x181 by the fault, 0x185 by bus-off
}

TEST(SimBusVirtualTime, BabblingNodeStarvesHigherIdentifiers) {
  TestDaemon daemon(true);
  SimBusControl control(daemon.socket_path());
  SimBus tx(daemon.socket_path(), named("tx")), rx(daemon.socket_path(), named("rx"));
  FaultRule babble{};
  babble.action = FaultAction::kBabble;
  babble.start_ns = 0;
  babble.end_ns = 5 * kMs;
  babble.frame = frame(0x001, {0xAA, 0xAA, 0xAA, 0xAA, 0xAA, 0xAA, 0xAA, 0xAA});
  control.add_fault(babble);
  const CanFilter not_babble[] = {{0x500, 0x7FF}};
  rx.set_filters(not_babble);
  control.start(2);
  std::thread t([&] {
    tx.send(frame(0x500, {1}));
    tx.clock().sleep_until(20 * kMs);
  });
  TimedFrame f;
  ASSERT_EQ(rx.receive(f, 15 * kMs), BusStatus::kOk);
  EXPECT_EQ(f.frame.id, 0x500u);
  EXPECT_GE(f.t_ns, 5 * kMs) << "the 0x500 frame had to wait for the babbling to stop";
  rx.clock().sleep_until(20 * kMs);
  t.join();
  const SimBusStatistics stats = control.statistics();
  EXPECT_GT(stats.load(), 0.2);
  bool saw_babble = false;
  for (const auto& s : stats.ids) saw_babble |= s.id == 0x001 && s.frames > 30;
  EXPECT_TRUE(saw_babble);
}

TEST(SimBusVirtualTime, ErrorFramesReachSubscribersOnly) {
  TestDaemon daemon(true);
  SimBusControl control(daemon.socket_path());
  BusOptions wants_errors = named("err");
  wants_errors.receive_error_frames = true;
  SimBus err(daemon.socket_path(), wants_errors), plain(daemon.socket_path(), named("plain"));
  FaultRule ef{};
  ef.action = FaultAction::kErrorFrame;
  ef.start_ns = 2 * kMs;
  control.add_fault(ef);
  control.start(2);
  std::thread t([&] {
    TimedFrame f;
    EXPECT_EQ(plain.receive(f, 10 * kMs), BusStatus::kTimeout);
  });
  TimedFrame f;
  ASSERT_EQ(err.receive(f, 10 * kMs), BusStatus::kOk);
  EXPECT_TRUE(f.frame.flags & kFlagError);
  EXPECT_GE(f.t_ns, 2 * kMs);
  EXPECT_EQ(err.stats().error_frames, 1u);
  err.clock().sleep_until(10 * kMs);
  t.join();
}

TEST(SimBusDaemon, RefusesASharedDirectory) {
  // /tmp is world-writable: the daemon must not put its socket there.
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl(ZENITH_CANBUS_PATH, ZENITH_CANBUS_PATH, "--socket", "/tmp/zenith-shared.sock",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
}

TEST(SimBusDaemon, WaitsSpinLongerInVirtualTimeUnlessTold) {
  cpu_set_t cpus;
  CPU_ZERO(&cpus);
  if (sched_getaffinity(0, sizeof(cpus), &cpus) != 0 || CPU_COUNT(&cpus) < 2)
    GTEST_SKIP() << "on one CPU nobody spins";
  struct Case {
    bool virtual_time;
    std::vector<std::string> args;
    std::int64_t spin_ns;
  };
  for (const Case& c : {Case{false, {}, 50'000}, Case{true, {}, 200'000},
                        Case{true, {"--spin-us", "20"}, 20'000}}) {
    DaemonProcess daemon(ZENITH_CANBUS_PATH, c.virtual_time, c.args);
    SimBus bus(daemon.socket_path(), named("node"));
    EXPECT_EQ(bus.spin_ns(), c.spin_ns) << (c.virtual_time ? "virtual" : "real") << " time";
  }
}

TEST(SimBusDaemon, ShutsDownOnRequest) {
  TestDaemon daemon(false);
  SimBusControl control(daemon.socket_path());
  control.shutdown();
  EXPECT_EQ(daemon.wait_exit(3000), 0);
}

}  // namespace
}  // namespace zenith::can::sim
