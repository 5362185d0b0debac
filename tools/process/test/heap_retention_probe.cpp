// heap_retention_probe retain|plain: the DDS writer's allocation pattern in a thread's own arena
// (4 MiB of 64 KiB blocks allocated, touched and freed, 20 times), with or without
// retain_freed_heap. Prints the thread's minor page faults after the first round; exits 0 when
// under 100, 1 when more, 2 when mallopt refused. Built without sanitizers: their allocators
// ignore mallopt, and the test wants glibc's.
#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "tools/process/heap_retention.hpp"

int main(int argc, char** argv) {
  if (argc != 2 || (std::string(argv[1]) != "retain" && std::string(argv[1]) != "plain")) {
    std::fprintf(stderr, "usage: heap_retention_probe retain|plain\n");
    return 3;
  }
  if (std::string(argv[1]) == "retain" && !zenith::process::retain_freed_heap()) return 2;
  long faults = -1;
  std::thread t([&] {
    constexpr int kBlocks = 64, kRounds = 20;
    constexpr std::size_t kBlock = 64 << 10;
    std::vector<void*> blocks(kBlocks);
    rusage before{};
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
    faults = after.ru_minflt - before.ru_minflt;
  });
  t.join();
  std::printf("%ld page faults after the first round\n", faults);
  return faults < 100 ? 0 : 1;
}
