#include "tools/process/heap_retention.hpp"

#include <malloc.h>

namespace zenith::process {

bool retain_freed_heap() noexcept {
  // Both together: setting the trim threshold alone also freezes the mmap threshold at its
  // 128 KiB default, and every larger block would be mapped and unmapped each time.
  const bool mmap_ok = ::mallopt(M_MMAP_THRESHOLD, 32 << 20) == 1;
  const bool trim_ok = ::mallopt(M_TRIM_THRESHOLD, 256 << 20) == 1;
  return mmap_ok && trim_ok;
}

}  // namespace zenith::process
