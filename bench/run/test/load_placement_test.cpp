// The load's argument vectors and the placement of a process's threads.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sched.h>
#include <unistd.h>

#include <thread>

#include "bench/run/load_processes.hpp"
#include "bench/run/placement.hpp"

namespace zenith::bench {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(LoadArgs, StressNgGetsEveryStressorAndTheCpus) {
  Load l;
  l.cpus = {0, 1};
  l.cpu_workers = 2;
  l.cpu_load_percent = 90;
  l.memory_workers = 1;
  l.memory_bytes = "64M";
  l.cache_workers = 1;
  EXPECT_THAT(stress_ng_args(l, 14.2),
              ElementsAre("--cpu", "2", "--cpu-load", "90", "--vm", "1", "--vm-bytes", "64M",
                          "--cache", "1", "--taskset", "0,1", "--timeout", "45s", "--quiet"));
  EXPECT_TRUE(stress_ng_args(Load{}, 10).empty());
}

TEST(LoadArgs, DdsperfPublishesAndSubscribesOnTheCasesDomain) {
  Load l;
  l.dds_rate_hz = 1000;
  l.dds_bytes = 4096;
  EXPECT_THAT(ddsperf_args(l, 7, 15, true),
              ElementsAre("-i", "7", "-D", "45", "pub", "1000Hz", "size", "4096"));
  EXPECT_THAT(ddsperf_args(l, 7, 15, false), ElementsAre("-i", "7", "-D", "45", "sub"));
}

TEST(LoadArgs, ProgramsAreFoundInPath) {
  EXPECT_FALSE(find_in_path("sh").empty());
  EXPECT_TRUE(find_in_path("zenith-no-such-program").empty());
}

TEST(Placement, AffinityIsSetOnEveryThreadAndDescribed) {
  // A child with two threads, placed on CPU 0 at normal priority (no privileges needed).
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::thread t([] { pause(); });
    pause();
    _exit(0);
  }
  usleep(100'000);
  ProcessPlacement p;
  p.cpus = {0};
  EXPECT_EQ(place_process(child, p), "");
  const std::string d = describe_threads(child);
  EXPECT_THAT(d, HasSubstr("2 threads"));
  EXPECT_THAT(d, HasSubstr("2 normal"));
  EXPECT_THAT(d, HasSubstr("CPUs 0"));
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  EXPECT_THAT(place_process(child, p), HasSubstr("no threads"));
}

TEST(Placement, ARefusedPriorityIsReportedNotFatal) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // Without RT budget (RLIMIT_RTPRIO 0 and no CAP_SYS_NICE once we drop to nobody) a
    // SCHED_FIFO request is refused.
    if (getuid() == 0 && setuid(65534) != 0) _exit(1);
    pause();
    _exit(0);
  }
  usleep(100'000);
  ProcessPlacement p;
  p.priority = 80;
  const std::string refused = place_process(child, p);
  if (getuid() == 0) {
    // Root may place another user's process: it is applied.
    EXPECT_EQ(refused, "");
    EXPECT_THAT(describe_threads(child), HasSubstr("SCHED_FIFO 80"));
  } else {
    EXPECT_THAT(refused, HasSubstr("SCHED_FIFO 80 refused"));
  }
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
}

}  // namespace
}  // namespace zenith::bench
