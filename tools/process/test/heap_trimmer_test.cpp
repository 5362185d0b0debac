// HeapTrimmer: the decision and the resident size here; against glibc's allocator in
// heap_trim_probe, a program built without sanitizers (their allocators ignore malloc_trim).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <string>

#include "tools/process/heap_trimmer.hpp"

namespace {

using zenith::process::trim_due;

TEST(HeapTrimmer, TrimsOnlyWhenTheGrowthSinceTheBaselineReachesTheSlack) {
  constexpr std::size_t kSlack = 1u << 20;
  EXPECT_FALSE(trim_due(10u << 20, 10u << 20, kSlack));
  EXPECT_FALSE(trim_due((10u << 20) + kSlack - 1, 10u << 20, kSlack));
  EXPECT_TRUE(trim_due((10u << 20) + kSlack, 10u << 20, kSlack));
  EXPECT_FALSE(trim_due(9u << 20, 10u << 20, kSlack));  // smaller than the baseline
}

TEST(HeapTrimmer, ReadsTheResidentSizeOfThisProcess) {
  const std::size_t rss = zenith::process::resident_bytes();
  EXPECT_GT(rss, 1u << 20);    // a test program with gtest is more than 1 MiB resident
  EXPECT_LT(rss, 4ull << 30);  // and far less than 4 GiB
}

TEST(HeapTrimmer, GivesRetainedPagesBackUnderGlibc) {
  const std::string command = std::string(ZENITH_HEAP_TRIM_PROBE);
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "heap_trim_probe's FAILED line names the check";
}

}  // namespace
