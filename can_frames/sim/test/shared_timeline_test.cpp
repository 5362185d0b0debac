// The shared virtual-time timeline: its queues, its scheduler driven directly in one process,
// and the daemon's side of it (a full bus, a client that dies holding the lock).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "can_frames/sim/daemon_process.hpp"
#include "can_frames/sim/frame_timing.hpp"
#include "can_frames/sim/shared_timeline.hpp"
#include "can_frames/sim/shm_channel.hpp"
#include "can_frames/sim/sim_bus.hpp"

namespace zenith::can::sim {
namespace {

constexpr std::int64_t kMs = 1'000'000;

CanFrame frame(std::uint32_t id, std::uint8_t len) {
  CanFrame f;
  f.id = id;
  f.len = len;
  for (std::uint8_t i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(0xA0 + i);
  return f;
}

WireMessage hello(const char* name, std::uint8_t flags = 0) {
  WireMessage m;
  m.type = MsgType::kHello;
  m.flags = flags;
  std::snprintf(m.name, sizeof(m.name), "%s", name);
  return m;
}

TEST(PodRing, KeepsOrderAcrossTheWrapAndRefusesWhenFull) {
  auto ring = std::make_unique<PodRing<std::uint64_t, 8>>();
  std::uint64_t next_in = 0, next_out = 0, v = 0;
  for (int round = 0; round < 50; ++round) {
    while (ring->push(next_in)) ++next_in;
    EXPECT_EQ(ring->size(), 8u);
    for (int k = 0; k < 5; ++k) {
      ASSERT_TRUE(ring->pop(v));
      EXPECT_EQ(v, next_out++);
    }
  }
  while (ring->pop(v)) EXPECT_EQ(v, next_out++);
  EXPECT_EQ(next_out, next_in);
  EXPECT_TRUE(ring->empty());
}

TEST(PodRing, ImpossibleIndicesReadAsEmpty) {
  auto ring = std::make_unique<PodRing<std::uint64_t, 8>>();
  ring->push(1);
  ring->tail.store(1000);  // a scribbled index: more than the ring apart
  std::uint64_t v = 0;
  EXPECT_FALSE(ring->peek(v));
  EXPECT_EQ(ring->size(), 0u);
}

// The scheduler alone, in one process: two participants, driven by hand.
class TimelineDriven : public ::testing::Test {
 protected:
  void SetUp() override {
    memory_ = SharedMemory::create("timeline-test", SharedTimeline::bytes());
    t_ = SharedTimeline::create(memory_.data(), 1'000'000, 0);
    a_ = t_.join(1, hello("a"));
    b_ = t_.join(2, hello("b"));
    ASSERT_NE(a_, kNoSlot);
    ASSERT_NE(b_, kNoSlot);
  }
  void block(std::uint32_t slot, std::int64_t wake_ns, bool on_frame) {
    TimelineSlot& s = t_.slot(slot);
    s.wake_ns = wake_ns;
    s.wake_on_frame = on_frame ? 1 : 0;
    s.blocked.store(1);
    t_.advance();
  }
  bool blocked(std::uint32_t slot) { return t_.slot(slot).blocked.load() != 0; }
  std::int64_t now() { return t_.header().now_ns.load(); }

  SharedMemory memory_;
  SharedTimeline t_;
  std::uint32_t a_ = kNoSlot, b_ = kNoSlot;
};

TEST_F(TimelineDriven, TimeWaitsForTheStartAndForEveryParticipant) {
  block(a_, 5 * kMs, false);
  block(b_, 3 * kMs, false);
  EXPECT_EQ(now(), 0);  // not started
  t_.request_start(2);
  t_.advance();
  EXPECT_EQ(now(), 3 * kMs);
  EXPECT_FALSE(blocked(b_));
  EXPECT_TRUE(blocked(a_));
  // b runs: time stands still until it blocks again.
  t_.advance();
  EXPECT_EQ(now(), 3 * kMs);
  block(b_, 10 * kMs, false);
  EXPECT_EQ(now(), 5 * kMs);
  EXPECT_FALSE(blocked(a_));
  EXPECT_TRUE(blocked(b_));
}

TEST_F(TimelineDriven, AFrameTakesItsBitTimeAndWakesOnlyWhoWaitsForFrames) {
  t_.request_start(2);
  block(a_, 5 * kMs, false);  // a sleeps: frames queue for it
  // b sends at 0 and waits for a frame or 20 ms.
  const CanFrame f = frame(0x181, 8);
  ASSERT_TRUE(t_.slot(b_).tx.push({f, 0}));
  t_.slot(b_).tx_pending = 1;
  block(b_, 20 * kMs, true);
  // a is woken at 5 ms (its deadline), with the frame, stamped at its end of transmission.
  EXPECT_EQ(now(), 5 * kMs);
  EXPECT_FALSE(blocked(a_));
  RxEntry e;
  ASSERT_TRUE(t_.slot(a_).rx.pop(e));
  EXPECT_EQ(e.frame, f);
  EXPECT_EQ(e.t_ns, bits_to_ns(frame_bits(f), 1'000'000));
  EXPECT_EQ(e.flags, 0u);
  EXPECT_FALSE(t_.slot(a_).rx.pop(e));
  EXPECT_FALSE(t_.slot(b_).rx.pop(e));  // no echo of its own frame
  const SimBusStatistics s = t_.statistics();
  ASSERT_EQ(s.ids.size(), 1u);
  EXPECT_EQ(s.ids[0].id, 0x181u);
  EXPECT_EQ(s.ids[0].frames, 1u);
  ASSERT_EQ(s.clients.size(), 2u);
  EXPECT_EQ(s.clients[0].name, "a");
  EXPECT_EQ(s.clients[0].received, 1u);
}

TEST_F(TimelineDriven, ALeavingClientsQueuedFramesStillGoOut) {
  t_.request_start(2);
  block(a_, 50 * kMs, true);
  ASSERT_TRUE(t_.slot(b_).tx.push({frame(0x200, 2), 0}));
  ASSERT_TRUE(t_.slot(b_).tx.push({frame(0x201, 2), 0}));
  t_.slot(b_).tx_pending = 1;
  t_.leave(b_, 2);
  t_.advance();
  // a wakes for the first frame; the second is still to come.
  EXPECT_FALSE(blocked(a_));
  RxEntry e;
  ASSERT_TRUE(t_.slot(a_).rx.pop(e));
  EXPECT_EQ(e.frame.id, 0x200u);
  EXPECT_EQ(e.flags, kRxWakes);
  block(a_, 50 * kMs, true);
  ASSERT_TRUE(t_.slot(a_).rx.pop(e));
  EXPECT_EQ(e.frame.id, 0x201u);
  // Leaving again with a stale connection number does nothing.
  t_.leave(a_, 99);
  EXPECT_TRUE(t_.slot(a_).participant());
}

TEST_F(TimelineDriven, TheFaultTableIsBounded) {
  FaultRule rule;
  for (std::size_t i = 0; i < kMaxFaultRules; ++i) EXPECT_TRUE(t_.add_fault(rule));
  EXPECT_FALSE(t_.add_fault(rule));
  t_.clear_faults();
  EXPECT_TRUE(t_.add_fault(rule));
}

struct TestDaemon : DaemonProcess {
  TestDaemon() : DaemonProcess(ZENITH_CANBUS_PATH, true) {}
};

BusOptions named(const std::string& name) {
  BusOptions o;
  o.client_name = name;
  return o;
}

TEST(SharedTimelineDaemon, AFullBusSaysSo) {
  TestDaemon daemon;
  std::vector<std::unique_ptr<SimBus>> clients;
  for (std::uint32_t i = 0; i < kMaxSlots; ++i) {
    // (Not "c" + std::to_string(i): GCC 12 at -O3 takes that for an overlapping memcpy.)
    std::string name = "c";
    name += std::to_string(i);
    clients.push_back(std::make_unique<SimBus>(daemon.socket_path(), named(name), true));
  }
  try {
    SimBus one_more(daemon.socket_path(), named("late"), true);
    FAIL() << "a 33rd client was let in";
  } catch (const BusError& e) {
    EXPECT_NE(std::string(e.what()).find("the bus is full (32 clients)"), std::string::npos)
        << e.what();
  }
  clients.pop_back();  // a slot is free again
  EXPECT_NO_THROW(SimBus(daemon.socket_path(), named("late"), true));
}

TEST(SharedTimelineDaemon, AClientThatDiesHoldingTheLockDoesNotStopTheBus) {
  TestDaemon daemon;
  SimBusControl control(daemon.socket_path());
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  if (child == 0) {
    // A participant that takes the timeline's lock and dies inside (as if killed mid-step).
    WireMessage welcome;
    int fds[2] = {-1, -1};
    std::size_t n = 0;
    const int fd = connect_to_daemon(
        daemon.socket_path(),
        [] {
          WireMessage h = hello("doomed");
          h.arg = kProtocolVersion;
          return h;
        }(),
        welcome, fds, 2, n);
    SharedMemory arena = SharedMemory::map(fds[1], SharedTimeline::bytes(), "child");
    const SharedTimeline t = SharedTimeline::attach(arena.data(), arena.size(), "child");
    new TimelineLock(t, client_lock_tag(static_cast<std::uint32_t>(welcome.arg >> 32)));
    (void)!::write(ready[1], "x", 1);
    ::pause();
    (void)fd;
    ::_exit(0);
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  SimBus a(daemon.socket_path(), named("a"));
  control.start(1);
  ASSERT_EQ(a.clock().sleep_until(5 * kMs), BusStatus::kOk);
  EXPECT_EQ(a.clock().now_ns(), 5 * kMs);
  ::close(ready[0]);
  ::close(ready[1]);
}

}  // namespace
}  // namespace zenith::can::sim
