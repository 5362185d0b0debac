#include "bench/run/os_floor.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sched.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace zenith::bench {
namespace {

namespace fs = std::filesystem;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using Args = std::vector<std::string>;

bool contains(const Args& a, const std::string& s) {
  return std::find(a.begin(), a.end(), s) != a.end();
}

class OsFloorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("os_floor_test-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
  std::string error_of(const fs::path& p) const {
    try {
      parse_cyclictest_json(p);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "(no error)";
  }
  fs::path dir_;
};

// --- the argument vector ---------------------------------------------------------------------

TEST(CyclictestArgs, RealTimePriorityOnOneCpu) {
  OsFloorOptions o;
  o.priority = 80;
  o.cpus = {1};
  o.duration_s = 5;
  o.json_path = "/tmp/x/floor.json";
  EXPECT_THAT(cyclictest_args(o),
              ElementsAre("-q", "-m", "-i", "10000", "-t", "1", "-a", "1", "-p", "80",
                          "--policy=fifo", "-D", "5", "-h", "100000", "--histfile=/dev/null",
                          "--json=/tmp/x/floor.json", "--default-system"));
}

TEST(CyclictestArgs, SeveralCpusAreACommaList) {
  OsFloorOptions o;
  o.priority = 90;
  o.cpus = {1, 0, 3};
  o.interval_us = 2500;
  o.json_path = "f.json";
  const Args a = cyclictest_args(o);
  const auto at = std::find(a.begin(), a.end(), "-a");
  ASSERT_NE(at, a.end());
  ASSERT_NE(at + 1, a.end());
  EXPECT_EQ(*(at + 1), "1,0,3");
  EXPECT_TRUE(contains(a, "2500"));
}

TEST(CyclictestArgs, NoCpusNoAffinity) {
  OsFloorOptions o;
  o.priority = 80;
  o.json_path = "f.json";
  const Args a = cyclictest_args(o);
  EXPECT_FALSE(contains(a, "-a"));
  EXPECT_TRUE(contains(a, "--policy=fifo"));
  EXPECT_TRUE(contains(a, "--default-system"));
}

TEST(CyclictestArgs, NormalPolicyHasNoPriority) {
  OsFloorOptions o;  // priority 0
  o.json_path = "f.json";
  const Args a = cyclictest_args(o);
  EXPECT_TRUE(contains(a, "--policy=other"));
  EXPECT_FALSE(contains(a, "-p"));
  EXPECT_FALSE(contains(a, "--policy=fifo"));
  EXPECT_TRUE(contains(a, "-m"));
  EXPECT_TRUE(contains(a, "-q"));
}

TEST(CyclictestArgs, DurationIsWholeSecondsRoundedUpAtLeastOne) {
  auto seconds = [](double d) {
    OsFloorOptions o;
    o.duration_s = d;
    o.json_path = "f.json";
    const Args a = cyclictest_args(o);
    return *(std::find(a.begin(), a.end(), "-D") + 1);
  };
  EXPECT_EQ(seconds(0.2), "1");
  EXPECT_EQ(seconds(1), "1");
  EXPECT_EQ(seconds(10), "10");
  EXPECT_EQ(seconds(10.5), "11");
  EXPECT_EQ(seconds(0.1 * 100), "10");  // 10.000000000000002 is still 10 s
}

TEST(CyclictestArgs, BadOptions) {
  auto with = [](auto change) {
    OsFloorOptions o;
    o.json_path = "f.json";
    change(o);
    return o;
  };
  EXPECT_THROW(cyclictest_args(with([](OsFloorOptions& o) { o.interval_us = 0; })),
               std::invalid_argument);
  EXPECT_THROW(cyclictest_args(with([](OsFloorOptions& o) { o.priority = 100; })),
               std::invalid_argument);
  EXPECT_THROW(cyclictest_args(with([](OsFloorOptions& o) { o.priority = -1; })),
               std::invalid_argument);
  EXPECT_THROW(cyclictest_args(with([](OsFloorOptions& o) { o.duration_s = 0; })),
               std::invalid_argument);
  EXPECT_THROW(cyclictest_args(with([](OsFloorOptions& o) { o.cpus = {-1}; })),
               std::invalid_argument);
  EXPECT_THROW(cyclictest_args(with([](OsFloorOptions& o) { o.json_path.clear(); })),
               std::invalid_argument);
}

// --- parsing ---------------------------------------------------------------------------------

// The shape of cyclictest 2.40's --json (trimmed from a real file).
std::string cyclictest_json(const std::string& histogram, long cycles, long min, long max,
                            double avg) {
  std::ostringstream s;
  s << R"({
  "file_version": 1,
  "cmdline:": "cyclictest -q -m -p 80 --policy=fifo -i 10000 -a 1 -t 1 -D 2 -h 100000",
  "rt_test_version:": "2.40",
  "return_code": 0,
  "sysinfo": {"sysname": "Linux", "realtime": 0},
  "num_threads": 1,
  "resolution_in_ns": 0,
  "thread": {
    "0": {
      "histogram": {)"
    << histogram << R"(},
      "cycles": )"
    << cycles << R"(,
      "min": )"
    << min << R"(,
      "max": )"
    << max << R"(,
      "avg": )"
    << avg << R"(,
      "cpu": 1,
      "node": 0
    }
  }
}
)";
  return s.str();
}

TEST_F(OsFloorTest, QuantilesFromTheHistogram) {
  // 100 samples: 50 at 10 µs, 40 at 20, 9 at 30, 1 at 40.
  const auto p = write(
      "c.json", cyclictest_json(R"("10": 50, "20": 40, "30": 9, "40": 1)", 100, 10, 40, 16.1));
  const OsFloor f = parse_cyclictest_json(p);
  EXPECT_EQ(f.samples, 100u);
  EXPECT_EQ(f.overflows, 0u);
  EXPECT_EQ(f.min_us, 10);
  EXPECT_EQ(f.p50_us, 10);   // cumulative 50 >= 0.5·100
  EXPECT_EQ(f.p99_us, 30);   // 99 >= 99
  EXPECT_EQ(f.p999_us, 40);  // 100 >= 99.9
  EXPECT_EQ(f.max_us, 40);
  EXPECT_DOUBLE_EQ(f.mean_us, 16.1);
  EXPECT_EQ(f.cpu, 1);
  using Bin = std::pair<int, std::uint64_t>;
  EXPECT_THAT(f.histogram_us, ElementsAre(Bin{10, 50}, Bin{20, 40}, Bin{30, 9}, Bin{40, 1}));
}

TEST_F(OsFloorTest, ThresholdIsInclusiveAndBinsAreSortedNumerically) {
  // Keys in text order "100" < "25" < "7": the parser must sort numerically.
  // 1000 samples: 7 µs ×499, 25 µs ×1, 100 µs ×500. p50 needs 500: reached at 25 exactly.
  const auto p =
      write("c.json", cyclictest_json(R"("100": 500, "25": 1, "7": 499)", 1000, 7, 100, 53.5));
  const OsFloor f = parse_cyclictest_json(p);
  EXPECT_EQ(f.p50_us, 25);
  EXPECT_EQ(f.p99_us, 100);
  EXPECT_EQ(f.histogram_us.front().first, 7);
  EXPECT_EQ(f.histogram_us.back().first, 100);
}

TEST_F(OsFloorTest, OverflowsAndAMaxBeyondTheHistogram) {
  // 1000 cycles, 998 in the histogram: 2 beyond 100 ms, the worst 150 ms.
  const auto p =
      write("c.json", cyclictest_json(R"("10": 500, "20": 489, "30": 9)", 1000, 10, 150000, 315.2));
  const OsFloor f = parse_cyclictest_json(p);
  EXPECT_EQ(f.samples, 1000u);
  EXPECT_EQ(f.overflows, 2u);
  EXPECT_EQ(f.p50_us, 10);
  EXPECT_EQ(f.p99_us, 30);       // cumulative 998 >= 990
  EXPECT_EQ(f.p999_us, 150000);  // 999 lies among the overflows: the max
  EXPECT_EQ(f.max_us, 150000);   // from "max", not the histogram's top bin
  EXPECT_DOUBLE_EQ(f.mean_us, 315.2);
}

TEST_F(OsFloorTest, WithoutTheSummaryFieldsTheHistogramGivesThem) {
  const auto p = write("c.json", R"({"thread": {"0": {"histogram": {"4": 3, "8": 1}}}})");
  const OsFloor f = parse_cyclictest_json(p);
  EXPECT_EQ(f.samples, 4u);
  EXPECT_EQ(f.min_us, 4);
  EXPECT_EQ(f.max_us, 8);
  EXPECT_DOUBLE_EQ(f.mean_us, 5);
  EXPECT_EQ(f.cpu, -1);
}

TEST_F(OsFloorTest, ErrorsNameTheFileAndTheProblem) {
  const fs::path missing = dir_ / "none.json";
  EXPECT_THAT(error_of(missing), HasSubstr(missing.string()));
  EXPECT_THAT(error_of(missing), HasSubstr("missing file"));

  const auto garbage = write("garbage.json", "# Histogram\n000000 000000\n");
  EXPECT_THAT(error_of(garbage), HasSubstr(garbage.string()));
  EXPECT_THAT(error_of(garbage), HasSubstr("not JSON"));
  // cyclictest prints "avg": -nan when it got no cycle at all.
  const auto nan = write("nan.json", R"({"thread": {"0": {"histogram": {}, "avg": -nan}}})");
  EXPECT_THAT(error_of(nan), HasSubstr("not JSON"));
  EXPECT_THAT(error_of(write("empty.json", "")), HasSubstr("not JSON"));

  const auto no_thread = write("nothread.json", R"({"num_threads": 0, "thread": {}})");
  EXPECT_THAT(error_of(no_thread), HasSubstr(no_thread.string()));
  EXPECT_THAT(error_of(no_thread), HasSubstr("no thread 0"));
  EXPECT_THAT(error_of(write("array.json", "[1, 2]")), HasSubstr("no thread 0"));

  const auto empty = write("emptyhist.json", cyclictest_json("", 0, 0, 0, 0));
  EXPECT_THAT(error_of(empty), HasSubstr(empty.string()));
  EXPECT_THAT(error_of(empty), HasSubstr("empty histogram"));
  EXPECT_THAT(error_of(write("nohist.json", cyclictest_json("", 200, 30, 90, 40))),
              HasSubstr("empty histogram (200 cycles but none in the histogram)"));

  EXPECT_THAT(error_of(write("key.json", R"({"thread": {"0": {"histogram": {"x1": 2}}}})")),
              HasSubstr("histogram key \"x1\" is not a latency"));
  EXPECT_THAT(error_of(write("count.json", R"({"thread": {"0": {"histogram": {"1": -2}}}})")),
              HasSubstr("histogram[\"1\"] is not a count"));
}

// --- the child process -----------------------------------------------------------------------

TEST_F(OsFloorTest, MissingBinaryIsAClearError) {
  OsFloorOptions o;
  o.json_path = dir_ / "c.json";
  o.cyclictest = "zenith-no-such-cyclictest";
  try {
    OsFloorRun run(o);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(),
                 "cyclictest not found (Debian package rt-tests; tools/setup installs it)");
  }
  o.cyclictest = (dir_ / "bin/cyclictest").string();
  EXPECT_THROW(OsFloorRun{o}, std::runtime_error);
}

// A stand-in for cyclictest: records its arguments, fails like an unprivileged cyclictest.
fs::path fake_cyclictest(const fs::path& dir, const std::string& body) {
  const fs::path p = dir / "fake-cyclictest";
  std::ofstream(p) << "#!/bin/sh\n" << body << "\n";
  fs::permissions(p, fs::perms::owner_all);
  return p;
}

TEST_F(OsFloorTest, ChildGetsTheArgumentVectorAndItsOutputGoesToTheLog) {
  OsFloorOptions o;
  o.priority = 80;
  o.cpus = {1};
  o.duration_s = 2;
  o.json_path = dir_ / "with space.json";
  o.stderr_log = dir_ / "cyclictest.log";
  o.cyclictest = fake_cyclictest(dir_,
                                 "for a in \"$@\"; do echo \"arg:$a\"; done\n"
                                 "echo 'Unable to change scheduling policy!' >&2\n"
                                 "exit 1")
                     .string();
  OsFloorRun run(o);
  ASSERT_TRUE(run.wait(std::chrono::seconds(10)));
  std::ifstream log(o.stderr_log);
  std::vector<std::string> got;
  for (std::string line; std::getline(log, line);) {
    if (line.rfind("arg:", 0) == 0) got.push_back(line.substr(4));
  }
  EXPECT_EQ(got, cyclictest_args(o));  // one argument each, spaces and all: no shell between
  try {
    run.result();
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cyclictest failed (exit status 1)"));
    EXPECT_THAT(e.what(), HasSubstr("Unable to change scheduling policy!"));
  }
}

TEST_F(OsFloorTest, StopEndsAChildThatIgnoresSigint) {
  OsFloorOptions o;
  o.json_path = dir_ / "c.json";
  o.stderr_log = dir_ / "c.log";
  o.cyclictest = fake_cyclictest(dir_, "trap '' INT\nwhile :; do sleep 0.05; done").string();
  OsFloorRun run(o);
  EXPECT_FALSE(run.wait(std::chrono::milliseconds(200)));
  const auto t0 = std::chrono::steady_clock::now();
  run.stop();
  EXPECT_TRUE(run.exited());
  EXPECT_GE(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(2900));
  EXPECT_TRUE(WIFSIGNALED(run.wait_status()));
  EXPECT_THAT([&] { run.result(); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("killed by signal 9")));
}

// cyclictest checks that it could switch to SCHED_FIFO whatever the policy asked for, so it
// needs CAP_SYS_NICE or an RLIMIT_RTPRIO; probed in a child so this process keeps its policy.
bool can_use_sched_fifo() {
  const pid_t pid = ::fork();
  if (pid == 0) {
    sched_param p{};
    p.sched_priority = 1;
    ::_exit(::sched_setscheduler(0, SCHED_FIFO, &p) == 0 ? 0 : 1);
  }
  int st = 0;
  return pid > 0 && ::waitpid(pid, &st, 0) == pid && WIFEXITED(st) && WEXITSTATUS(st) == 0;
}

bool cyclictest_installed() {
  const char* env = std::getenv("PATH");
  std::stringstream dirs(env ? env : "/usr/bin:/bin");
  for (std::string d; std::getline(dirs, d, ':');) {
    if (::access((fs::path(d) / "cyclictest").c_str(), X_OK) == 0) return true;
  }
  return false;
}

#define SKIP_WITHOUT_CYCLICTEST()                                                              \
  if (!cyclictest_installed()) {                                                               \
    GTEST_SKIP() << "cyclictest is not installed (Debian package rt-tests)";                   \
  }                                                                                            \
  if (!can_use_sched_fifo()) {                                                                 \
    GTEST_SKIP() << "cyclictest needs CAP_SYS_NICE or RLIMIT_RTPRIO > 0 even at normal "       \
                    "priority (it checks that it could use SCHED_FIFO), and this process has " \
                    "neither";                                                                 \
  }

void expect_ordered(const OsFloor& f) {
  EXPECT_LE(f.min_us, f.p50_us);
  EXPECT_LE(f.p50_us, f.p99_us);
  EXPECT_LE(f.p99_us, f.p999_us);
  EXPECT_LE(f.p999_us, f.max_us);
  EXPECT_GT(f.mean_us, 0);
  EXPECT_LE(f.mean_us, f.max_us);
}

TEST_F(OsFloorTest, RealOneSecondAtNormalPriority) {
  SKIP_WITHOUT_CYCLICTEST();
  OsFloorOptions o;  // 10 ms, SCHED_OTHER, any CPU
  o.duration_s = 1;
  o.json_path = dir_ / "floor.json";
  o.stderr_log = dir_ / "cyclictest.log";
  OsFloorRun run(o);
  ASSERT_TRUE(run.wait(std::chrono::seconds(20))) << "cyclictest -D 1 still running after 20 s";
  const OsFloor f = run.result();
  EXPECT_GE(f.samples, 50u);
  EXPECT_LE(f.samples, 101u);
  expect_ordered(f);
  std::uint64_t in_hist = 0;
  for (const auto& [latency, count] : f.histogram_us) in_hist += count;
  EXPECT_EQ(in_hist + f.overflows, f.samples);
  RecordProperty("p99_us", std::to_string(f.p99_us));
  RecordProperty("max_us", std::to_string(f.max_us));
}

TEST_F(OsFloorTest, RealStopWritesTheResultsSoFar) {
  SKIP_WITHOUT_CYCLICTEST();
  OsFloorOptions o;
  o.duration_s = 30;
  o.json_path = dir_ / "floor.json";
  o.stderr_log = dir_ / "cyclictest.log";
  OsFloorRun run(o);
  EXPECT_FALSE(run.wait(std::chrono::milliseconds(1000)));
  run.stop();  // SIGINT: cyclictest ends and writes its JSON
  ASSERT_TRUE(run.exited());
  const OsFloor f = run.result();
  EXPECT_GT(f.samples, 0u);
  EXPECT_LT(f.samples, 1000u);  // well short of 30 s
  expect_ordered(f);
}

}  // namespace
}  // namespace zenith::bench
