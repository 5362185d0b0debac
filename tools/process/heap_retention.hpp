// Keeping freed heap memory in the process instead of giving it back to the kernel, and
// reaching the heap's high-water mark at start instead of hours into a run.
//
// Why: glibc trims a heap whose free top passes 128 KiB (MADV_DONTNEED for a thread's arena) and
// maps big blocks afresh each time. A DDS writer thread allocates a sample, the receive thread
// frees it once acknowledged, the arena is trimmed, and the next samples fault the same pages
// in again: 20 000 page faults in the controller's writer thread per 640 s pass, at 10-12 µs
// each on the development VM (docs/PERFORMANCE.md), taken from the CPUs the loop runs on.
//
// Retained memory alone still grows: the samples in flight peak higher now and then, the heap's
// top moves up to hold them and touches fresh pages, each thread in an arena of its own. Over an
// hour of the soak that was 0.4 to 2.4 MB in the controller with a flat live heap
// (docs/soak.md). reserve_heap puts every thread in one arena and touches its pages up front.
#pragma once

#include <cstddef>

namespace zenith::process {

/// Trim threshold 256 MiB and a fixed mmap threshold of 32 MiB (mallopt), process-wide: memory
/// once touched stays mapped, so a steady allocation pattern stops faulting after warm-up.
/// Call at the start of main, before threads. Returns false if glibc refused a setting.
bool retain_freed_heap() noexcept;

/// What the controller and the plant reserve: twice the largest heap either reached in a
/// two-hour soak case (the controller's, 8.2 MB).
inline constexpr std::size_t kHeapReserveBytes = 16u << 20;

/// The reserve a process takes: none in virtual time, where no page fault is timed and making
/// 16 MiB resident cost 3-4 ms of each case's start on the development VM (docs/PERFORMANCE.md).
constexpr std::size_t heap_reserve_bytes(bool virtual_time) noexcept {
  return virtual_time ? 0 : kHeapReserveBytes;
}

/// One malloc arena for every thread (M_ARENA_MAX 1), and `bytes` of it made resident now
/// (MADV_POPULATE_WRITE, or a write to each page on kernels before 5.14) and freed, so that
/// the heap grows into pages it already has. After retain_freed_heap (which keeps the block
/// resident once freed and below the mmap threshold), before any thread starts (a thread keeps
/// the arena it first allocated in). The threads that allocate are the DDS ones; the 10 ms
/// loop never does, so the one arena's lock costs it nothing. Returns false if glibc refused
/// the arena setting or the block could not be allocated.
bool reserve_heap(std::size_t bytes) noexcept;

}  // namespace zenith::process
