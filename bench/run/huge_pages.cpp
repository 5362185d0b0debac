#include "bench/run/huge_pages.hpp"

#include <sys/mman.h>

#include <cstdint>

namespace zenith::bench {

std::size_t advise_huge_pages(const void* data, std::size_t bytes) noexcept {
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const auto begin = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t first = (begin + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t last = (begin + bytes) & ~(kHuge - 1);
  if (data == nullptr || last <= first) return 0;
  const std::size_t n = last - first;
  return ::madvise(reinterpret_cast<void*>(first), n, MADV_HUGEPAGE) == 0 ? n : 0;
}

}  // namespace zenith::bench
