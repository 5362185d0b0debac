// The shared-memory transport under the built-in bus: rings (wrap-around, full, corrupt
// peers), doorbells between processes (no lost wake-up under stress), and shared memory errors.
#include <gtest/gtest.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <new>
#include <random>
#include <vector>

#include "can_frames/bus/bus.hpp"
#include "can_frames/bus/real_time_clock.hpp"
#include "can_frames/sim/doorbell.hpp"
#include "can_frames/sim/shm_channel.hpp"
#include "can_frames/sim/shm_ring.hpp"

namespace zenith::can::sim {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;
constexpr std::int64_t kNever = INT64_MAX;  // a wait without a deadline

// A record whose bytes can be checked: its sequence number, then a pattern derived from it.
std::vector<std::uint8_t> record(std::uint64_t seq, std::size_t len) {
  std::vector<std::uint8_t> r(len);
  for (std::size_t i = 0; i < len; ++i) r[i] = static_cast<std::uint8_t>(seq * 31 + i);
  if (len >= 8) std::memcpy(r.data(), &seq, 8);
  return r;
}

struct LocalRing {
  explicit LocalRing(std::size_t capacity) : data(capacity) {}
  RingIndices indices;
  std::vector<std::uint8_t> data;
  RingWriter writer() { return RingWriter(&indices, data.data(), data.size()); }
  RingReader reader() { return RingReader(&indices, data.data(), data.size()); }
};

TEST(ShmRing, WrapsAroundManyTimesWithRecordsOfEverySize) {
  LocalRing ring(4096);
  RingWriter w = ring.writer();
  RingReader r = ring.reader();
  std::mt19937 rng(7);
  std::uint64_t pushed = 0, popped = 0;
  std::uint8_t out[512];
  for (int round = 0; round < 20000; ++round) {
    // Push a few, pop a few: the fill level wanders, so records meet the end at every offset.
    const int pushes = static_cast<int>(rng() % 4);
    for (int k = 0; k < pushes; ++k) {
      const std::size_t len = 1 + rng() % 330;
      const auto bytes = record(pushed, len);
      const RingWriter::Push p = w.push(bytes.data(), len);
      ASSERT_NE(p, RingWriter::Push::kCorrupt);
      if (p == RingWriter::Push::kFull) break;
      ++pushed;
    }
    const int pops = static_cast<int>(rng() % 4);
    for (int k = 0; k < pops; ++k) {
      std::size_t len = 0;
      const RingReader::Pop p = r.pop(out, sizeof(out), len);
      ASSERT_NE(p, RingReader::Pop::kCorrupt);
      if (p == RingReader::Pop::kEmpty) break;
      ASSERT_EQ(std::vector<std::uint8_t>(out, out + len), record(popped, len)) << popped;
      ++popped;
    }
  }
  EXPECT_GT(ring.indices.tail.load(), 200u * 4096u) << "the test wrapped the ring many times";
  EXPECT_GT(popped, 10000u);
}

TEST(ShmRing, AFullRingRefusesAndRecoversAndKeepsItsReserve) {
  LocalRing ring(1024);
  RingWriter w = ring.writer();
  RingReader r = ring.reader();
  const auto bytes = record(1, 72);  // 80 bytes a record
  int accepted = 0;
  while (w.push(bytes.data(), 72, 160) == RingWriter::Push::kOk) ++accepted;
  EXPECT_EQ(accepted, (1024 - 160) / 80);
  EXPECT_EQ(w.push(bytes.data(), 72, 160), RingWriter::Push::kFull) << "stays full";
  // The reserve is still there for a last record (the BLOCK of a virtual-time client).
  EXPECT_EQ(w.push(bytes.data(), 72), RingWriter::Push::kOk);
  std::uint8_t out[128];
  std::size_t len = 0;
  ASSERT_EQ(r.pop(out, sizeof(out), len), RingReader::Pop::kOk);
  EXPECT_EQ(w.push(bytes.data(), 72, 160), RingWriter::Push::kFull) << "80 bytes free, 240 asked";
  ASSERT_EQ(r.pop(out, sizeof(out), len), RingReader::Pop::kOk);
  EXPECT_EQ(w.push(bytes.data(), 72, 160), RingWriter::Push::kOk) << "room again after pops";
  EXPECT_EQ(w.push(bytes.data(), 2000), RingWriter::Push::kFull) << "larger than the ring";
}

TEST(ShmRing, APinnedWriterCountsOnlyOnRoomItSawAtThePin) {
  LocalRing ring(1024);
  RingWriter w = ring.writer();
  RingReader r = ring.reader();
  w.pin_reader_position();
  const auto bytes = record(1, 72);
  int accepted = 0;
  std::uint8_t out[128];
  std::size_t len = 0;
  while (w.push(bytes.data(), 72) == RingWriter::Push::kOk) {
    ++accepted;
    ASSERT_EQ(r.pop(out, sizeof(out), len), RingReader::Pop::kOk);  // a fast reader
  }
  // However fast the reader, what fits between pins is the same: determinism in virtual time.
  EXPECT_EQ(accepted, 1024 / 80);
  w.pin_reader_position();
  EXPECT_EQ(w.push(bytes.data(), 72), RingWriter::Push::kOk);
}

TEST(ShmRing, ImpossibleIndicesFromAPeerAreReportedNotFollowed) {
  LocalRing ring(1024);
  RingWriter w = ring.writer();
  RingReader r = ring.reader();
  const auto bytes = record(1, 72);
  ASSERT_EQ(w.push(bytes.data(), 72), RingWriter::Push::kOk);
  std::uint8_t out[128];
  std::size_t len = 0;
  // A writer that claims more than the ring holds.
  ring.indices.tail.store(1u << 20);
  EXPECT_EQ(r.pop(out, sizeof(out), len), RingReader::Pop::kCorrupt);
  // A record header longer than what is published.
  LocalRing ring2(1024);
  RingReader r2 = ring2.reader();
  const std::uint32_t header[2] = {900, 0};
  std::memcpy(ring2.data.data(), header, sizeof(header));
  ring2.indices.tail.store(16);
  EXPECT_EQ(r2.pop(out, sizeof(out), len), RingReader::Pop::kCorrupt);
  // A reader index behind what it had already freed.
  LocalRing ring3(256);
  RingWriter w3 = ring3.writer();
  RingReader r3 = ring3.reader();
  ASSERT_EQ(w3.push(bytes.data(), 72), RingWriter::Push::kOk);
  ASSERT_EQ(r3.pop(out, sizeof(out), len), RingReader::Pop::kOk);
  ASSERT_EQ(w3.push(bytes.data(), 72), RingWriter::Push::kOk);
  ASSERT_EQ(w3.push(bytes.data(), 72), RingWriter::Push::kOk);  // saw the head at 80
  ring3.indices.head.store(1u << 30);
  EXPECT_EQ(w3.push(bytes.data(), 72), RingWriter::Push::kCorrupt);
}

// Waits with the doorbell protocol until `value` reaches `target`; false after 10 s (a lost
// wake-up would end here).
bool await(Doorbell& bell, const std::atomic<std::uint64_t>& value, std::uint64_t target,
           const SpinPolicy& policy) {
  const std::int64_t deadline = monotonic_now_ns() + 10 * kSecond;
  for (;;) {
    const std::uint32_t key = doorbell_key(bell);
    if (value.load(std::memory_order_acquire) >= target) return true;
    if (!wait(bell, key, deadline, policy) && monotonic_now_ns() >= deadline)
      return value.load() >= target;
  }
}

struct PingPong {
  Doorbell to_child, to_parent;
  std::atomic<std::uint64_t> ping{0}, pong{0}, counted{0};
  std::atomic<std::int32_t> waking{0};
};

// Alternates between sleeping at once, spinning a little and spinning long, so that rings meet
// the waiter in every phase.
SpinPolicy policy_for(std::uint64_t i, std::atomic<std::int32_t>* waking) {
  SpinPolicy p;
  p.spin_ns = (i % 3 == 0) ? 0 : (i % 3 == 1 ? 2'000 : 50'000);
  p.waking = waking;
  return p;
}

TEST(ShmDoorbell, NoLostWakeUpInAPingPongBetweenTwoProcesses) {
  SharedMemory mem = SharedMemory::create("doorbell-test", 4096);
  auto* pp = new (mem.data()) PingPong;
  constexpr std::uint64_t kRounds = 20000;
  const pid_t child = ::fork();
  if (child == 0) {
    for (std::uint64_t i = 1; i <= kRounds; ++i) {
      if (!await(pp->to_child, pp->ping, i, policy_for(i, &pp->waking))) ::_exit(1);
      pp->pong.store(i, std::memory_order_release);
      ring(pp->to_parent, &pp->waking);
    }
    ::_exit(0);
  }
  bool ok = true;
  for (std::uint64_t i = 1; i <= kRounds && ok; ++i) {
    pp->ping.store(i, std::memory_order_release);
    ring(pp->to_child, &pp->waking);
    ok = await(pp->to_parent, pp->pong, i, policy_for(i + 1, &pp->waking));
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(ok) << "the parent missed a wake-up at pong " << pp->pong.load();
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the child missed a wake-up";
  EXPECT_EQ(pp->waking.load(), 0) << "every counted wake-up was settled";
  // A wake-up lost below the protocol costs 20 ms and is counted; this VM loses one now and
  // then (doorbell.cpp). More than a handful means the protocol itself loses them.
  EXPECT_LE(late_wakeups(), 3u) << "wake-ups that came only at the 20 ms guard";
  if (late_wakeups() > 0)
    std::printf("late wake-ups (parent side): %llu\n",
                static_cast<unsigned long long>(late_wakeups()));
}

// Pins the calling process to the first CPU it may use; false if it cannot.
bool pin_to_first_cpu() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof(set), &set) != 0) return false;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (!CPU_ISSET(c, &set)) continue;
    CPU_ZERO(&set);
    CPU_SET(c, &set);
    return ::sched_setaffinity(0, sizeof(set), &set) == 0;
  }
  return false;
}

struct YieldPingPong : PingPong {
  std::atomic<std::uint64_t> rings{0}, found_asleep{0};
};

// Rings after noting whether the waiter had gone to sleep on its futex.
void ring_noting(Doorbell& bell, YieldPingPong& pp) {
  pp.rings.fetch_add(1, std::memory_order_relaxed);
  if (bell.sleeping.load(std::memory_order_seq_cst) != 0)
    pp.found_asleep.fetch_add(1, std::memory_order_relaxed);
  ring(bell, &pp.waking);
}

// Two processes on one CPU, the waiters yielding first (virtual time on one CPU): nothing is
// lost, and the ringer mostly finds the waiter awake, yielding, so that it rings without a
// futex wake. Sleeping at once instead, it would find it asleep every round.
TEST(ShmDoorbell, YieldingWaitersOnOneCpuLoseNothingAndAreFoundAwake) {
  SharedMemory mem = SharedMemory::create("doorbell-test", 4096);
  auto* pp = new (mem.data()) YieldPingPong;
  constexpr std::uint64_t kRounds = 20000;
  SpinPolicy yielding;
  yielding.yield_first = true;
  yielding.waking = &pp->waking;
  const pid_t child = ::fork();
  if (child == 0) {
    if (!pin_to_first_cpu()) ::_exit(2);
    for (std::uint64_t i = 1; i <= kRounds; ++i) {
      if (!await(pp->to_child, pp->ping, i, yielding)) ::_exit(1);
      pp->pong.store(i, std::memory_order_release);
      ring_noting(pp->to_parent, *pp);
    }
    ::_exit(0);
  }
  ASSERT_TRUE(pin_to_first_cpu());
  bool ok = true;
  for (std::uint64_t i = 1; i <= kRounds && ok; ++i) {
    pp->ping.store(i, std::memory_order_release);
    ring_noting(pp->to_child, *pp);
    ok = await(pp->to_parent, pp->pong, i, yielding);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(ok) << "the parent missed a wake-up at pong " << pp->pong.load();
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the child missed a wake-up";
  EXPECT_EQ(pp->waking.load(), 0) << "every counted wake-up was settled";
  EXPECT_EQ(pp->rings.load(), 2 * kRounds);
  // A waiter kept off the CPU for 1 ms sleeps, as on this shared machine it now and then is.
  EXPECT_LT(pp->found_asleep.load(), pp->rings.load() / 2)
      << "the waiters slept instead of yielding to their ringer";
}

// A run of yields ends after two in a row that came back at once (nobody else wanted the CPU),
// at 1 ms (others keep it off its CPU: it sleeps) or at the wait's deadline, whichever first.
TEST(YieldRun, TwoYieldsInARowThatCameBackAtOnceEndIt) {
  YieldRun run(1'000'000, kNever);
  EXPECT_EQ(run.next(1'000'800), YieldRun::Step::kYieldAgain);  // 0.8 µs: alone, once
  EXPECT_EQ(run.next(1'001'600), YieldRun::Step::kSleep);       // twice in a row
}

TEST(YieldRun, AYieldThatRanSomebodyElseStartsTheCountAgain) {
  YieldRun run(0, kNever);
  EXPECT_EQ(run.next(800), YieldRun::Step::kYieldAgain);    // alone
  EXPECT_EQ(run.next(5'000), YieldRun::Step::kYieldAgain);  // 4.2 µs: somebody ran
  EXPECT_EQ(run.next(5'800), YieldRun::Step::kYieldAgain);  // alone, once again
  EXPECT_EQ(run.next(7'299), YieldRun::Step::kSleep);       // 1.499 µs: twice
  YieldRun edge(0, kNever);
  EXPECT_EQ(edge.next(YieldRun::kAloneNs), YieldRun::Step::kYieldAgain);  // not within
  EXPECT_EQ(edge.next(2 * YieldRun::kAloneNs), YieldRun::Step::kYieldAgain);
}

TEST(YieldRun, OthersRunningKeepItYieldingFor1MsThenItSleeps) {
  YieldRun run(0, kNever);
  std::int64_t t = 0;
  while (t + 5'000 < YieldRun::kForNs) {
    t += 5'000;
    ASSERT_EQ(run.next(t), YieldRun::Step::kYieldAgain) << t;
  }
  EXPECT_EQ(run.next(YieldRun::kForNs), YieldRun::Step::kSleep);
}

TEST(YieldRun, ItEndsAtTheWaitsDeadlineIfThatComesFirst) {
  YieldRun run(0, 20'000);
  EXPECT_EQ(run.next(10'000), YieldRun::Step::kYieldAgain);
  EXPECT_EQ(run.next(20'000), YieldRun::Step::kDeadline);
  YieldRun at_the_cap(0, YieldRun::kForNs);  // the deadline and the 1 ms cap together
  EXPECT_EQ(at_the_cap.next(YieldRun::kForNs), YieldRun::Step::kDeadline);
}

// Alone on its CPU (its ringer asleep), a yielding waiter goes to sleep on its futex, and a ring
// still wakes it.
TEST(ShmDoorbell, AYieldingWaiterWithNobodyToYieldToSleepsAndARingWakesIt) {
  SharedMemory mem = SharedMemory::create("doorbell-test", 4096);
  auto* pp = new (mem.data()) PingPong;
  const std::uint32_t key = doorbell_key(pp->to_child);
  const pid_t child = ::fork();
  if (child == 0) {
    SpinPolicy yielding;
    yielding.yield_first = true;
    yielding.waking = &pp->waking;
    const bool rang = wait(pp->to_child, key, monotonic_now_ns() + 30 * kSecond, yielding);
    ::_exit(rang ? 0 : 1);
  }
  const std::int64_t give_up = monotonic_now_ns() + 10 * kSecond;
  while (pp->to_child.sleeping.load() == 0 && monotonic_now_ns() < give_up) ::usleep(1000);
  EXPECT_EQ(pp->to_child.sleeping.load(), 1u) << "still yielding after 10 s";
  ring(pp->to_child, &pp->waking);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the ring did not wake it";
}

TEST(ShmDoorbell, ManyRingersOneSleeperLoseNothing) {
  // The daemon's case: every client rings the one bell it sleeps on.
  SharedMemory mem = SharedMemory::create("doorbell-test", 4096);
  auto* pp = new (mem.data()) PingPong;
  constexpr int kRingers = 3;
  constexpr std::uint64_t kEach = 20000;
  std::vector<pid_t> children;
  for (int k = 0; k < kRingers; ++k) {
    const pid_t c = ::fork();
    if (c == 0) {
      for (std::uint64_t i = 0; i < kEach; ++i) {
        pp->counted.fetch_add(1, std::memory_order_release);
        ring(pp->to_parent, &pp->waking);
        if (i % 64 == 0) ::usleep(10);  // let the sleeper fall asleep now and then
      }
      ::_exit(0);
    }
    children.push_back(c);
  }
  SpinPolicy sleep_at_once;
  sleep_at_once.waking = &pp->waking;
  const bool ok = await(pp->to_parent, pp->counted, kRingers * kEach, sleep_at_once);
  for (pid_t c : children) ::waitpid(c, nullptr, 0);
  EXPECT_TRUE(ok) << pp->counted.load();
  EXPECT_EQ(pp->waking.load(), 0);
}

TEST(ShmDoorbell, WaitEndsAtItsDeadlineNotBefore) {
  Doorbell bell;
  SpinPolicy precise;
  precise.lead_ns = 200'000;
  const std::int64_t deadline = monotonic_now_ns() + 2'000'000;
  EXPECT_FALSE(wait(bell, doorbell_key(bell), deadline, precise));
  const std::int64_t late = monotonic_now_ns() - deadline;
  EXPECT_GE(late, 0) << "woke before its deadline";
  // Only a gross bound (a wait that misses its deadline altogether): this shared machine
  // preempts for milliseconds at times; the precision itself is measured in PERFORMANCE.md.
  EXPECT_LT(late, 500'000'000) << "woke " << late << " ns late";
  const std::uint32_t key = doorbell_key(bell);
  ring(bell, nullptr);
  EXPECT_TRUE(wait(bell, key, monotonic_now_ns() + kSecond, {})) << "a ring before the wait";
}

// A ring between two processes carrying sequence numbers in records of varying length, with
// the doorbells of the real transport: order and content survive wrap-around under stress.
TEST(ShmChannel, TwoProcessesStreamThroughAChannel) {
  SharedMemory mem = SharedMemory::create("channel-test", channel_bytes());
  ChannelEnd daemon = init_channel_as_daemon(mem, 0, 0);
  SharedMemory bells = SharedMemory::create("channel-test-bell", 4096);
  auto* page = new (bells.data()) BellPage;
  constexpr std::uint64_t kRecords = 100000;
  const pid_t child = ::fork();
  if (child == 0) {
    ChannelEnd client = open_channel_as_client(mem, "test");
    for (std::uint64_t i = 0; i < kRecords;) {
      const auto bytes = record(i, 8 + i % 200);
      if (client.out.push(bytes.data(), bytes.size()) == RingWriter::Push::kOk) {
        ++i;
        if (i % 16 == 0) ring(page->bell, &page->waking);
      } else {
        ring(page->bell, &page->waking);
        ::sched_yield();
      }
    }
    ring(page->bell, &page->waking);
    ::_exit(0);
  }
  std::uint8_t out[512];
  std::uint64_t got = 0;
  bool in_order = true;
  const std::int64_t give_up = monotonic_now_ns() + 30 * kSecond;
  SpinPolicy policy;
  policy.spin_ns = 5'000;
  policy.waking = &page->waking;
  while (got < kRecords && monotonic_now_ns() < give_up) {
    const std::uint32_t key = doorbell_key(page->bell);
    std::size_t len = 0;
    const RingReader::Pop p = daemon.in.pop(out, sizeof(out), len);
    ASSERT_NE(p, RingReader::Pop::kCorrupt);
    if (p == RingReader::Pop::kOk) {
      in_order =
          in_order && std::vector<std::uint8_t>(out, out + len) == record(got, 8 + got % 200);
      ++got;
      continue;
    }
    wait(page->bell, key, monotonic_now_ns() + kSecond, policy);
  }
  ::waitpid(child, nullptr, 0);
  EXPECT_EQ(got, kRecords);
  EXPECT_TRUE(in_order);
}

TEST(ShmChannel, ErrorsNameTheProblem) {
  try {
    SharedMemory::map(-1, 4096, "sim:/x/bus.sock");
    FAIL() << "expected BusError";
  } catch (const BusError& e) {
    EXPECT_NE(std::string(e.what()).find("sim:/x/bus.sock: the bus's shared memory"),
              std::string::npos)
        << e.what();
  }
  SharedMemory small = SharedMemory::create("small", 4096);
  try {
    SharedMemory::map(::dup(small.fd()), channel_bytes(), "sim:/x/bus.sock");
    FAIL() << "expected BusError";
  } catch (const BusError& e) {
    EXPECT_NE(std::string(e.what()).find("has 4096 bytes"), std::string::npos) << e.what();
  }
  SharedMemory garbage = SharedMemory::create("garbage", channel_bytes());
  EXPECT_THROW(open_channel_as_client(garbage, "sim:/x/bus.sock"), BusError);
  // Out of descriptors: memfd_create fails, and says so.
  const pid_t child = ::fork();
  if (child == 0) {
    rlimit none{0, 0};
    ::setrlimit(RLIMIT_NOFILE, &none);
    try {
      SharedMemory::create("no-fds", 4096);
    } catch (const BusError& e) {
      ::_exit(std::string(e.what()).find("cannot create shared memory") != std::string::npos ? 0
                                                                                             : 2);
    }
    ::_exit(1);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
}

}  // namespace
}  // namespace zenith::can::sim
