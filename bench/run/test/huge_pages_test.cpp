// advise_huge_pages: which part of a buffer it advises (the 2 MiB-aligned inside), and nothing
// for buffers too small to hold one aligned huge page.
#include "bench/run/huge_pages.hpp"

#include <gtest/gtest.h>
#include <sys/mman.h>

#include <cstdint>
#include <filesystem>
#include <vector>

namespace zenith::bench {
namespace {

constexpr std::size_t kHuge = std::size_t{2} << 20;

bool kernel_has_thp() {
  return std::filesystem::exists("/sys/kernel/mm/transparent_hugepage/enabled");
}

TEST(HugePages, OnlyTheAlignedInsideOfABufferIsAdvised) {
  if (!kernel_has_thp()) GTEST_SKIP() << "no transparent huge pages in this kernel";
  // 8 MiB mapped, so that an aligned 2 MiB boundary lies inside at a known place.
  const std::size_t map_bytes = 4 * kHuge;
  void* map =
      ::mmap(nullptr, map_bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(map, MAP_FAILED);
  const auto base = reinterpret_cast<std::uintptr_t>(map);
  const std::uintptr_t boundary = (base + kHuge - 1) & ~(kHuge - 1);
  // 2 MiB starting 4 KiB after a boundary hold no whole aligned huge page.
  const auto* start = reinterpret_cast<const char*>(boundary + 4096);
  EXPECT_EQ(advise_huge_pages(start, kHuge), 0u) << "no whole aligned page inside";
  // From 4 KiB before a boundary, 2 MiB + 8 KiB: the one huge page after the boundary.
  EXPECT_EQ(advise_huge_pages(reinterpret_cast<const char*>(boundary) - 4096, kHuge + 8192), kHuge);
  EXPECT_EQ(advise_huge_pages(reinterpret_cast<const char*>(boundary), 2 * kHuge), 2 * kHuge);
  ::munmap(map, map_bytes);
}

TEST(HugePages, SmallAndEmptyBuffersAreLeftAlone) {
  std::vector<double> small(1000);
  EXPECT_EQ(advise_huge_pages(small), 0u);
  EXPECT_EQ(advise_huge_pages(nullptr, 10 * kHuge), 0u);
  const std::vector<int> empty;
  EXPECT_EQ(advise_huge_pages(empty), 0u);
}

}  // namespace
}  // namespace zenith::bench
