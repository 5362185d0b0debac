// retain_freed_heap is process-wide and only means something with glibc's allocator: the checks
// run heap_retention_probe, a separate program built without sanitizers.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <string>

namespace {

int probe(const char* mode) {
  const std::string command = std::string(ZENITH_HEAP_PROBE) + " " + mode + " > /dev/null";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(HeapRetention, FreedMemoryIsReusedWithoutPageFaults) {
  EXPECT_EQ(probe("retain"), 0) << "1: the arena was trimmed and faulted in again; 2: refused";
}

TEST(HeapRetention, WithoutItGlibcTrimsAndTheSamePagesFaultAgain) {
  // The reason for the setting: if glibc stops trimming by itself, the setting can go.
  EXPECT_EQ(probe("plain"), 1);
}

}  // namespace
