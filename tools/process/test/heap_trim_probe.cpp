// heap_trim_probe: HeapTrimmer against glibc's allocator, in a program of its own built without
// sanitizers (their allocators ignore malloc_trim and mallopt). With retain_freed_heap, 4 MiB
// allocated, touched and freed in a thread's arena stay resident; a look that sees the growth
// trims and gives them back; the next look finds nothing due; the trimmer's own thread trims
// too. Prints the figures; exits 0 when all hold, 1 naming the first that did not.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>
#include <vector>

#include "tools/process/heap_retention.hpp"
#include "tools/process/heap_trimmer.hpp"

namespace {

using zenith::process::resident_bytes;

constexpr std::size_t kMiB = 1u << 20;

// 4 MiB in 64 KiB blocks, touched and freed but for the last (a sample still in flight, which
// keeps the free blocks from merging into the arena's top), in a thread of its own (its own
// arena). Returns the block kept.
void* churn() {
  void* kept = nullptr;
  std::thread t([&kept] {
    std::vector<void*> blocks(65);
    for (auto& b : blocks) {
      b = std::malloc(64 << 10);
      std::memset(b, 1, 64 << 10);
    }
    kept = blocks.back();
    blocks.pop_back();
    for (auto& b : blocks) std::free(b);
  });
  t.join();
  return kept;
}

int failed(const char* what) {
  std::printf("FAILED: %s\n", what);
  return 1;
}

}  // namespace

int main() {
  if (!zenith::process::retain_freed_heap()) return failed("mallopt refused");
  {
    zenith::process::HeapTrimmer trimmer({std::chrono::hours(1), kMiB});
    if (trimmer.check_once()) return failed("a trim without growth");
    const std::size_t before = resident_bytes();
    void* kept = churn();
    const std::size_t grown = resident_bytes();
    std::printf("resident %zu kB, after the churn %zu kB\n", before >> 10, grown >> 10);
    if (grown < before + 3 * kMiB) return failed("the churn did not stay resident");
    if (!trimmer.check_once()) return failed("no trim after 4 MiB of growth");
    const std::size_t after = resident_bytes();
    std::printf("after the trim %zu kB, released %llu kB\n", after >> 10,
                static_cast<unsigned long long>(trimmer.stats().released_bytes >> 10));
    if (after + 3 * kMiB > grown) return failed("the trim did not give 3 MiB back");
    if (trimmer.check_once()) return failed("a second trim without growth");
    std::free(kept);
  }
  // One arena: the churn's blocks all freed merge into the heap's top, which the trim returns.
  zenith::process::HeapTrimmer trimmer({std::chrono::milliseconds(20), kMiB});
  std::free(churn());
  for (int i = 0; i < 500 && trimmer.stats().trims == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::printf("the thread: %llu checks, %llu trims\n",
              static_cast<unsigned long long>(trimmer.stats().checks),
              static_cast<unsigned long long>(trimmer.stats().trims));
  if (trimmer.stats().trims == 0) return failed("the thread did not trim within 10 s");
  return 0;
}
