// Probabilistic fault rules: the rule logic as a unit (ActiveFault, FaultRng), the rule on the
// wire, and a real zenith-canbus in virtual time losing 1 % of the frames, the same ones every
// run with the same seed, driven through SimBusControl and through zenith-canbus-ctl.
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "can_frames/sim/daemon_process.hpp"
#include "can_frames/sim/fault_rules.hpp"
#include "can_frames/sim/sim_bus.hpp"
#include "can_frames/sim/wire_protocol.hpp"

namespace zenith::can::sim {
namespace {

constexpr std::int64_t kMs = 1'000'000;

struct TestDaemon : DaemonProcess {
  explicit TestDaemon(bool virtual_time) : DaemonProcess(ZENITH_CANBUS_PATH, virtual_time) {}
};

BusOptions named(const char* name) {
  BusOptions o;
  o.client_name = name;
  return o;
}

// Frame number `seq` of a run: the number in its first two bytes.
CanFrame numbered(std::uint32_t id, int seq) {
  CanFrame f;
  f.id = id;
  f.len = 2;
  f.data[0] = static_cast<std::uint8_t>(seq & 0xFF);
  f.data[1] = static_cast<std::uint8_t>(seq >> 8);
  return f;
}

int number_of(const CanFrame& f) { return f.data[0] | f.data[1] << 8; }

FaultRule drop_rule(std::uint32_t id, std::uint32_t ppm, std::uint64_t seed) {
  FaultRule r{};
  r.action = FaultAction::kDrop;
  r.filter_id = id;
  r.filter_mask = 0x7FF;
  r.probability_ppm = ppm;
  r.seed = seed;
  return r;
}

// The frames out of `n` matching ones that `rule` affects, by their index.
std::vector<int> affected_indices(const FaultRule& rule, int n) {
  ActiveFault active(rule);
  std::vector<int> out;
  for (int i = 0; i < n; ++i) {
    if (active.affects(numbered(rule.filter_id, i), 0, false)) out.push_back(i);
  }
  return out;
}

// Binomial bound: mean ± 6 standard deviations (outside it about once in 5e8 seeds).
void expect_binomial(std::size_t count, int n, double p) {
  const double mean = n * p, sigma = std::sqrt(n * p * (1 - p));
  EXPECT_GE(static_cast<double>(count), mean - 6 * sigma) << "n " << n << ", p " << p;
  EXPECT_LE(static_cast<double>(count), mean + 6 * sigma) << "n " << n << ", p " << p;
}

// --- the rule logic as a unit ---------------------------------------------------------------

TEST(FaultProbability, RngIsSplitMix64) {
  // The reference outputs for seed 0: a changed stream would change every recorded run.
  FaultRng rng(0);
  EXPECT_EQ(rng.next(), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(rng.next(), 0x6E789E6AA1B965F4ull);
  EXPECT_EQ(rng.next(), 0x06C45D188009454Full);
}

TEST(FaultProbability, OnePercentDropIsWithinABinomialBound) {
  constexpr int kFrames = 100'000;
  for (std::uint64_t seed : {0ull, 1ull, 42ull, 0xDEADBEEFull}) {
    const auto dropped = affected_indices(drop_rule(0x181, 10'000, seed), kFrames);
    expect_binomial(dropped.size(), kFrames, 0.01);
  }
  expect_binomial(affected_indices(drop_rule(0x181, 500'000, 3), kFrames).size(), kFrames, 0.5);
  expect_binomial(affected_indices(drop_rule(0x181, 1, 3), 10'000'000).size(), 10'000'000, 1e-6);
}

TEST(FaultProbability, TheSameSeedDropsTheSameFramesAnotherSeedOthers) {
  constexpr int kFrames = 20'000;
  const auto a = affected_indices(drop_rule(0x181, 10'000, 7), kFrames);
  const auto b = affected_indices(drop_rule(0x181, 10'000, 7), kFrames);
  const auto c = affected_indices(drop_rule(0x181, 10'000, 8), kFrames);
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  // Not merely shifted: the two seeds share few frames (about 1 % of them by chance).
  std::vector<int> common;
  std::set_intersection(a.begin(), a.end(), c.begin(), c.end(), std::back_inserter(common));
  EXPECT_LT(common.size(), a.size() / 4);
}

TEST(FaultProbability, FramesTheRuleDoesNotMatchDrawNothing) {
  // Other identifiers in between do not shift the decisions on the matching frames.
  const FaultRule rule = drop_rule(0x181, 10'000, 7);
  ActiveFault active(rule);
  std::vector<int> dropped;
  for (int i = 0; i < 20'000; ++i) {
    EXPECT_FALSE(active.affects(numbered(0x182, i), 0, false));
    if (active.affects(numbered(0x181, i), 0, false)) dropped.push_back(i);
    EXPECT_FALSE(active.affects(numbered(0x701, i), 0, false));
  }
  EXPECT_EQ(dropped, affected_indices(rule, 20'000));
}

TEST(FaultProbability, ProbabilityZeroDropsNone) {
  for (std::uint64_t seed : {0ull, 7ull}) {
    EXPECT_TRUE(affected_indices(drop_rule(0x181, 0, seed), 100'000).empty());
  }
}

TEST(FaultProbability, TheDefaultStillDropsEveryMatchingFrame) {
  FaultRule r{};
  EXPECT_EQ(r.probability_ppm, 1'000'000u);
  EXPECT_EQ(r.probability_ppm, kProbabilityPpmAll);
  EXPECT_EQ(r.seed, 0u);
  r.filter_id = 0x181;
  r.filter_mask = 0x7FF;
  EXPECT_EQ(affected_indices(r, 1000).size(), 1000u);
  ActiveFault active(r);
  EXPECT_FALSE(active.affects(numbered(0x182, 0), 0, false));
  EXPECT_EQ(active.affected, 0u);
}

TEST(FaultProbability, MaxCountCountsOnlyTheAffectedFrames) {
  const auto unlimited = affected_indices(drop_rule(0x181, 10'000, 9), 100'000);
  ASSERT_GT(unlimited.size(), 10u);
  FaultRule limited = drop_rule(0x181, 10'000, 9);
  limited.max_count = 5;
  ActiveFault active(limited);
  std::vector<int> dropped;
  for (int i = 0; i < 100'000; ++i) {
    if (active.affects(numbered(0x181, i), 0, false)) dropped.push_back(i);
  }
  // The first five of the same stream, not the first five frames.
  EXPECT_EQ(dropped, std::vector<int>(unlimited.begin(), unlimited.begin() + 5));
  EXPECT_EQ(active.affected, 5u);
}

TEST(FaultProbability, TimeWindowAndDelayedFramesAreNotDrawnFor) {
  FaultRule delay = drop_rule(0x181, 500'000, 11);
  delay.action = FaultAction::kDelay;
  delay.start_ns = 10 * kMs;
  delay.end_ns = 20 * kMs;
  ActiveFault active(delay);
  ActiveFault reference(delay);
  for (int i = 0; i < 1000; ++i) {
    EXPECT_FALSE(active.affects(numbered(0x181, i), 5 * kMs, false)) << "before start_ns";
    EXPECT_FALSE(active.affects(numbered(0x181, i), 20 * kMs, false)) << "at end_ns";
    EXPECT_FALSE(active.affects(numbered(0x181, i), 15 * kMs, true)) << "delayed already";
    EXPECT_EQ(active.affects(numbered(0x181, i), 15 * kMs, false),
              reference.affects(numbered(0x181, i), 15 * kMs, false))
        << i;
  }
  EXPECT_EQ(active.affected, reference.affected);
  expect_binomial(active.affected, 1000, 0.5);
}

TEST(FaultProbability, AProbabilityAboveOneIsRejected) {
  EXPECT_EQ(fault_rule_error(drop_rule(0x181, 1'000'000, 0)), "");
  EXPECT_EQ(fault_rule_error(drop_rule(0x181, 0, 0)), "");
  const std::string why = fault_rule_error(drop_rule(0x181, 1'000'001, 0));
  EXPECT_NE(why.find("probability 1000001 ppm is above 1000000 ppm"), std::string::npos) << why;
  FaultRule off{};
  off.action = FaultAction::kBusOff;
  EXPECT_EQ(fault_rule_error(off), "");
  off.probability_ppm = 500'000;
  EXPECT_NE(fault_rule_error(off).find("drop, delay and corrupt only, not to bus-off"),
            std::string::npos)
      << fault_rule_error(off);
}

// --- on the wire ----------------------------------------------------------------------------

TEST(FaultProbability, TheRuleCrossesTheWireWhole) {
  int fds[2];
  ASSERT_EQ(::socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds), 0);
  WireMessage m;
  m.type = MsgType::kFaultAdd;
  m.fault = drop_rule(0x181, 12'345, 0x0123456789ABCDEFull);
  m.fault.max_count = 77;
  ASSERT_LE(offsetof(WireMessage, fault) + offsetof(FaultRule, seed) + sizeof(std::uint64_t),
            wire_size(m));
  ASSERT_EQ(send_message(fds[0], m, false), 0);
  WireMessage got;
  ASSERT_EQ(receive_message(fds[1], got, false), 0);
  EXPECT_EQ(got.type, MsgType::kFaultAdd);
  EXPECT_EQ(got.fault.probability_ppm, 12'345u);
  EXPECT_EQ(got.fault.seed, 0x0123456789ABCDEFull);
  EXPECT_EQ(got.fault.max_count, 77u);
  // A fault message cut before its seed (a client of an older layout) is malformed.
  const std::size_t cut = offsetof(WireMessage, fault) + offsetof(FaultRule, seed);
  EXPECT_FALSE(is_well_formed(m, cut));
  EXPECT_TRUE(is_well_formed(m, wire_size(m)));
  ASSERT_EQ(::send(fds[0], &m, cut, 0), static_cast<ssize_t>(cut));
  EXPECT_EQ(receive_message(fds[1], got, false), EPROTO);
  ::close(fds[0]);
  ::close(fds[1]);
}

// --- through a real daemon, in virtual time -------------------------------------------------

constexpr int kDaemonFrames = 10'000;

struct DropRun {
  std::vector<int> dropped;  ///< numbers of the 0x181 frames that never arrived
  int others = 0;            ///< 0x182 frames received (never dropped)
  SimBusStatistics stats;
};

// tx sends kDaemonFrames numbered 0x181 frames in bursts of 50 every 5 ms, with one 0x182
// after each burst; rx records what arrives. `add_rules` installs the faults before the start.
DropRun run_drops(const std::function<void(TestDaemon&, SimBusControl&)>& add_rules) {
  TestDaemon daemon(true);
  SimBusControl control(daemon.socket_path());
  SimBus tx(daemon.socket_path(), named("tx")), rx(daemon.socket_path(), named("rx"));
  add_rules(daemon, control);
  control.start(2);
  constexpr int kBurst = 50;
  const std::int64_t end = (kDaemonFrames / kBurst + 1) * 5 * kMs;
  std::thread t([&] {
    for (int i = 0; i < kDaemonFrames; i += kBurst) {
      tx.clock().sleep_until((i / kBurst + 1) * 5 * kMs);
      for (int k = i; k < i + kBurst; ++k) tx.send(numbered(0x181, k));
      tx.send(numbered(0x182, i));
    }
    tx.clock().sleep_until(end + 10 * kMs);
  });
  DropRun run;
  std::vector<bool> seen(kDaemonFrames, false);
  TimedFrame f;
  while (rx.receive(f, end) == BusStatus::kOk) {
    if (f.frame.id == 0x181) seen[static_cast<std::size_t>(number_of(f.frame))] = true;
    if (f.frame.id == 0x182) ++run.others;
  }
  rx.clock().sleep_until(end + 10 * kMs);
  t.join();
  for (int i = 0; i < kDaemonFrames; ++i) {
    if (!seen[static_cast<std::size_t>(i)]) run.dropped.push_back(i);
  }
  run.stats = control.statistics();
  return run;
}

void expect_counted(const DropRun& run) {
  EXPECT_EQ(run.others, kDaemonFrames / 50) << "0x182 matches no rule";
  EXPECT_EQ(run.stats.dropped, run.dropped.size());
  bool saw_181 = false;
  for (const auto& s : run.stats.ids) {
    if (s.id == 0x181) {
      saw_181 = true;
      EXPECT_EQ(s.frames, static_cast<std::uint64_t>(kDaemonFrames)) << "dropped frames still ran";
      EXPECT_EQ(s.dropped, run.dropped.size());
    }
    if (s.id == 0x182) {
      EXPECT_EQ(s.dropped, 0u);
    }
  }
  EXPECT_TRUE(saw_181);
}

TEST(FaultProbabilityDaemon, OnePercentIsLostTheSameFramesEveryRun) {
  auto with_seed = [](std::uint64_t seed) {
    return [seed](TestDaemon&, SimBusControl& control) {
      control.add_fault(drop_rule(0x181, 10'000, seed));
    };
  };
  const DropRun first = run_drops(with_seed(7));
  const DropRun second = run_drops(with_seed(7));
  const DropRun other = run_drops(with_seed(8));
  expect_binomial(first.dropped.size(), kDaemonFrames, 0.01);
  expect_binomial(other.dropped.size(), kDaemonFrames, 0.01);
  EXPECT_EQ(first.dropped, second.dropped);
  EXPECT_NE(first.dropped, other.dropped);
  // The daemon decides exactly as the rule logic does over the same frames.
  EXPECT_EQ(first.dropped, affected_indices(drop_rule(0x181, 10'000, 7), kDaemonFrames));
  expect_counted(first);
  expect_counted(second);
  expect_counted(other);
}

TEST(FaultProbabilityDaemon, ProbabilityZeroLosesNothingAndMaxCountCountsLosses) {
  const DropRun none = run_drops(
      [](TestDaemon&, SimBusControl& control) { control.add_fault(drop_rule(0x181, 0, 7)); });
  EXPECT_TRUE(none.dropped.empty());
  expect_counted(none);
  const DropRun limited = run_drops([](TestDaemon&, SimBusControl& control) {
    FaultRule r = drop_rule(0x181, 10'000, 7);
    r.max_count = 10;
    control.add_fault(r);
  });
  const auto all = affected_indices(drop_rule(0x181, 10'000, 7), kDaemonFrames);
  ASSERT_GE(all.size(), 10u);
  EXPECT_EQ(limited.dropped, std::vector<int>(all.begin(), all.begin() + 10));
  expect_counted(limited);
}

TEST(FaultProbabilityDaemon, InvalidProbabilityIsRejected) {
  TestDaemon daemon(true);
  SimBusControl control(daemon.socket_path());
  // SimBusControl refuses to send it...
  try {
    control.add_fault(drop_rule(0x181, 1'000'001, 0));
    FAIL() << "expected BusError";
  } catch (const BusError& e) {
    EXPECT_NE(std::string(e.what()).find("probability 1000001 ppm is above 1000000 ppm"),
              std::string::npos)
        << e.what();
  }
  // ...and the daemon refuses it from a client that sends it anyway, and installs nothing.
  WireMessage hello;
  hello.type = MsgType::kHello;
  hello.arg = kProtocolVersion;
  hello.flags = kHelloControl;
  std::snprintf(hello.name, sizeof(hello.name), "rogue");
  WireMessage welcome;
  int bell_fd = -1;
  std::size_t nfds = 0;
  const int fd = connect_to_daemon(daemon.socket_path(), hello, welcome, &bell_fd, 1, nfds);
  if (nfds == 1) ::close(bell_fd);
  WireMessage bad;
  bad.type = MsgType::kFaultAdd;
  bad.fault = drop_rule(0x181, 2'000'000, 0);
  ASSERT_EQ(send_message(fd, bad, false), 0);
  pollfd p{fd, POLLIN, 0};
  ASSERT_EQ(::poll(&p, 1, 5000), 1) << "no answer to a bad rule";
  WireMessage answer;
  ASSERT_EQ(receive_message(fd, answer, false), 0);
  EXPECT_EQ(answer.type, MsgType::kError);
  EXPECT_NE(std::string(answer.name).find("fault rule refused"), std::string::npos) << answer.name;
  ::close(fd);
  SimBus tx(daemon.socket_path(), named("tx")), rx(daemon.socket_path(), named("rx"));
  control.start(2);
  std::thread t([&] {
    for (int i = 0; i < 20; ++i) tx.send(numbered(0x181, i));
    tx.clock().sleep_until(20 * kMs);
  });
  int got = 0;
  TimedFrame f;
  while (rx.receive(f, 10 * kMs) == BusStatus::kOk) ++got;
  rx.clock().sleep_until(20 * kMs);
  t.join();
  EXPECT_EQ(got, 20) << "the refused rule must not drop anything";
  EXPECT_EQ(control.statistics().dropped, 0u);
}

// --- zenith-canbus-ctl ----------------------------------------------------------------------

struct CtlResult {
  int status = -1;
  std::string output;
};

CtlResult run_ctl(const std::string& args) {
  const std::string command = std::string(ZENITH_CANBUS_CTL_PATH) + " " + args + " 2>&1";
  CtlResult r;
  FILE* p = ::popen(command.c_str(), "r");
  if (!p) return r;
  char buf[512];
  while (std::fgets(buf, sizeof(buf), p)) r.output += buf;
  const int status = ::pclose(p);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

TEST(FaultProbabilityCtl, BadValuesNameTheOptionAndTheValue) {
  // Checked before connecting: no bus is needed to be told.
  const std::string fault = "--socket /nonexistent/bus.sock fault drop --id 0x181 ";
  struct Case {
    const char* args;
    const char* expected;
  };
  for (const Case& c : {
           Case{"--probability 1.5", "--probability 1.5: out of range"},
           Case{"--probability -0.01", "--probability -0.01: out of range"},
           Case{"--probability abc", "--probability 'abc': expected a fraction from 0 to 1"},
           Case{"--probability 0.01x", "--probability '0.01x': expected a fraction"},
           Case{"--probability nan", "--probability 'nan': expected a fraction"},
           Case{"--probability 1e-9", "--probability 1e-9: below the resolution of 1 ppm"},
           Case{"--seed -1", "--seed '-1': expected an unsigned 64-bit integer"},
           Case{"--seed 12abc", "--seed '12abc': expected an unsigned 64-bit integer"},
           Case{"--seed 18446744073709551616", "--seed '18446744073709551616': expected"},
       }) {
    const CtlResult r = run_ctl(fault + c.args);
    EXPECT_EQ(r.status, 2) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.args << ": " << r.output;
  }
  const CtlResult off =
      run_ctl("--socket /nonexistent/bus.sock fault bus-off --start-ms 1 --probability 0.5");
  EXPECT_EQ(off.status, 2);
  EXPECT_NE(off.output.find("--probability: applies to drop, delay and corrupt, not to bus-off"),
            std::string::npos)
      << off.output;
}

TEST(FaultProbabilityCtl, ARuleFromTheCommandLineDropsTheSameFrames) {
  const DropRun run = run_drops([](TestDaemon& daemon, SimBusControl&) {
    const CtlResult r =
        run_ctl("--socket " + daemon.socket_path() +
                " fault drop --id 0x181 --mask 0x7FF --probability 0.01 --seed 0x2A");
    EXPECT_EQ(r.status, 0) << r.output;
  });
  EXPECT_EQ(run.dropped, affected_indices(drop_rule(0x181, 10'000, 42), kDaemonFrames));
  expect_counted(run);
}

}  // namespace
}  // namespace zenith::can::sim
