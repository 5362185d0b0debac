// retain_freed_heap is process-wide and only means something with glibc's allocator: the checks
// run heap_retention_probe, a separate program built without sanitizers.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "tools/process/heap_retention.hpp"

namespace {

int probe(const char* mode) {
  const std::string command = std::string(ZENITH_HEAP_PROBE) + " " + mode + " > /dev/null";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(HeapRetention, FreedMemoryIsReusedWithoutPageFaults) {
  EXPECT_EQ(probe("retain"), 0) << "1: the arena was trimmed and faulted in again; 2: refused";
}

TEST(HeapRetention, AReservedHeapServesANewThreadWithoutPageFaults) {
  EXPECT_EQ(probe("reserve"), 0) << "1: the thread faulted fresh pages in; 2: refused";
}

TEST(HeapRetention, WithoutAReserveANewThreadFaultsItsFirstRoundIn) {
  // What the reserve is for: retained memory alone serves a thread's first round from pages
  // that were never touched (a heap high-water mark still to come).
  const std::string command = std::string(ZENITH_HEAP_PROBE) + " retain";
  FILE* out = popen(command.c_str(), "r");
  ASSERT_NE(out, nullptr);
  long first = -1, later = -1;
  ASSERT_EQ(std::fscanf(out, "%ld page faults in the first round, %ld", &first, &later), 2);
  pclose(out);
  EXPECT_GE(first, 500);  // 4 MiB is 1024 pages
}

TEST(HeapRetention, WithoutItGlibcTrimsAndTheSamePagesFaultAgain) {
  // The reason for the setting: if glibc stops trimming by itself, the setting can go.
  EXPECT_EQ(probe("plain"), 1);
}

TEST(HeapRetention, OnlyARealTimeRunReservesTheHeap) {
  EXPECT_EQ(zenith::process::heap_reserve_bytes(false), zenith::process::kHeapReserveBytes);
  EXPECT_EQ(zenith::process::heap_reserve_bytes(true), 0u);
}

}  // namespace
