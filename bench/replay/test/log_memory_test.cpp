// A log is read in bounded memory: loading it, going through its frames and cutting them into
// cycles hold no more heap for a log of 200 000 lines than for one of 2000. This executable
// counts every allocation (operator new replaced), so it runs alone.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "bench/replay/cycles.hpp"
#include "bench/replay/replay_log.hpp"
#include "bench/replay/test/replay_test_util.hpp"

namespace {

std::atomic<std::size_t> live_bytes{0};
std::atomic<std::size_t> peak_bytes{0};

void* counted(std::size_t n) {
  // The size before the block, to count its release.
  auto* p = static_cast<std::size_t*>(std::malloc(n + sizeof(std::max_align_t)));
  if (p == nullptr) throw std::bad_alloc();
  *p = n;
  const std::size_t now = live_bytes.fetch_add(n) + n;
  std::size_t peak = peak_bytes.load();
  while (now > peak && !peak_bytes.compare_exchange_weak(peak, now)) {
  }
  return reinterpret_cast<char*>(p) + sizeof(std::max_align_t);
}

void uncounted(void* q) noexcept {
  if (q == nullptr) return;
  auto* p = reinterpret_cast<std::size_t*>(static_cast<char*>(q) - sizeof(std::max_align_t));
  live_bytes.fetch_sub(*p);
  std::free(p);
}

}  // namespace

void* operator new(std::size_t n) { return counted(n); }
void* operator new[](std::size_t n) { return counted(n); }
void operator delete(void* p) noexcept { uncounted(p); }
void operator delete[](void* p) noexcept { uncounted(p); }
void operator delete(void* p, std::size_t) noexcept { uncounted(p); }
void operator delete[](void* p, std::size_t) noexcept { uncounted(p); }

namespace zenith::bench::replay {
namespace {

// The heap the reading of a log of `cycles` cycles holds at its peak, above what was live
// before: loading, two passes over the frames, and the SYNC count.
std::size_t peak_heap_reading(std::int64_t cycles) {
  const auto path = test::synthetic_run(cycles).write(test::test_dir() / "run.log");
  const std::size_t before = live_bytes.load();
  peak_bytes = before;
  std::size_t syncs = 0;
  {
    const RecordedLog log = load_log(path);
    for (const LoggedFrame& f : log.frames) syncs += f.frame.id == 0x080 ? 1 : 0;
    std::size_t plant = 0;
    for (const LoggedFrame& f : log.frames) plant += f.side == Side::kPlant ? 1 : 0;
    EXPECT_EQ(plant, log.plant_frames);
  }
  EXPECT_EQ(syncs, static_cast<std::size_t>(cycles));
  return peak_bytes.load() - before;
}

TEST(LogMemory, ReadingALogTakesTheSameHeapWhateverItsLength) {
  const std::size_t small = peak_heap_reading(150);     // 2251 lines
  const std::size_t large = peak_heap_reading(15'000);  // 225 001 lines, 11 MB
  // Frames held in memory would cost 72 bytes each: 16 MB for the large log.
  EXPECT_LT(large, 512u * 1024) << "small log: " << small << " bytes";
  EXPECT_LT(large, small + 64 * 1024) << "small log: " << small << " bytes";
}

TEST(LogMemory, TheCyclesOfALogAreAllItKeeps) {
  const auto path = test::synthetic_run(15'000).write(test::test_dir() / "run.log");
  const RecordedLog log = load_log(path);
  const std::size_t before = live_bytes.load();
  peak_bytes = before;
  const ControllerOutput out = controller_cycles(log.frames);
  ASSERT_EQ(out.cycles.size(), 15'000u);
  // The cycles' vector (it doubles as it grows) and the reader's buffer, not the 225 001 frames.
  const std::size_t cycles_bytes = out.cycles.capacity() * sizeof(ControllerCycle);
  EXPECT_LT(peak_bytes.load() - before, 2 * cycles_bytes + 512 * 1024);
}

}  // namespace
}  // namespace zenith::bench::replay
