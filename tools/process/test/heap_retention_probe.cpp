// heap_retention_probe retain|plain|reserve: the DDS writer's allocation pattern in a thread of
// its own (4 MiB of 64 KiB blocks allocated, touched and freed, 20 times), with
// retain_freed_heap, without it, or with retain_freed_heap and reserve_heap(8 MiB). Prints the
// thread's minor page faults in the first round and after it. Exits 0 when the rounds after the
// first (reserve: every round, the first too) fault under 100 times, 1 when more, 2 when a
// setting was refused. Built without sanitizers: their allocators ignore mallopt, and the test
// wants glibc's.
#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "tools/process/heap_retention.hpp"

int main(int argc, char** argv) {
  const std::string mode = argc == 2 ? argv[1] : "";
  if (mode != "retain" && mode != "plain" && mode != "reserve") {
    std::fprintf(stderr, "usage: heap_retention_probe retain|plain|reserve\n");
    return 3;
  }
  if (mode != "plain" && !zenith::process::retain_freed_heap()) return 2;
  if (mode == "reserve" && !zenith::process::reserve_heap(8u << 20)) return 2;
  long first_faults = -1, faults = -1;
  std::thread t([&] {
    constexpr int kBlocks = 64, kRounds = 20;
    constexpr std::size_t kBlock = 64 << 10;
    std::vector<void*> blocks(kBlocks);
    rusage start{}, before{};
    getrusage(RUSAGE_THREAD, &start);
    for (int round = 0; round < kRounds; ++round) {
      if (round == 1) getrusage(RUSAGE_THREAD, &before);
      for (auto& b : blocks) {
        b = std::malloc(kBlock);
        std::memset(b, round, kBlock);
      }
      for (auto& b : blocks) std::free(b);
    }
    rusage after{};
    getrusage(RUSAGE_THREAD, &after);
    first_faults = before.ru_minflt - start.ru_minflt;
    faults = after.ru_minflt - before.ru_minflt;
  });
  t.join();
  std::printf("%ld page faults in the first round, %ld after it\n", first_faults, faults);
  const long judged = mode == "reserve" ? first_faults + faults : faults;
  return judged < 100 ? 0 : 1;
}
