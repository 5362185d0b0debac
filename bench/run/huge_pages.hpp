// Transparent huge pages for the bench's big recording buffers. A page fault costs 10-12 µs on
// the development VM (docs/PERFORMANCE.md): a 640 s pass touches about 100 MB of recording, 25 000
// faults of 4 KiB against 50 of 2 MiB, and each of them takes a CPU from the processes under test.
#pragma once

#include <cstddef>

namespace zenith::bench {

/// Asks the kernel (madvise MADV_HUGEPAGE) to back the 2 MiB-aligned part of [data, data + bytes)
/// with huge pages. Returns the bytes it asked for: 0 when the range holds no aligned 2 MiB, or
/// when the kernel refused (no THP support; the buffer simply stays on small pages).
std::size_t advise_huge_pages(const void* data, std::size_t bytes) noexcept;

/// The same for a vector's reserved storage.
template <class Vector>
std::size_t advise_huge_pages(const Vector& v) noexcept {
  return advise_huge_pages(v.data(), v.capacity() * sizeof(typename Vector::value_type));
}

}  // namespace zenith::bench
