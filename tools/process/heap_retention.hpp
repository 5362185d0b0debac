// Keeping freed heap memory in the process instead of giving it back to the kernel.
//
// Why: glibc trims a heap whose free top passes 128 KiB (MADV_DONTNEED for a thread's arena) and
// maps big blocks afresh each time. A DDS writer thread allocates a sample, the receive thread
// frees it once acknowledged, the arena is trimmed, and the next samples fault the same pages
// in again: 20 000 page faults in the controller's writer thread per 640 s pass, at 10-12 µs
// each on the development VM (docs/PERFORMANCE.md), taken from the CPUs the loop runs on.
#pragma once

namespace zenith::process {

/// Trim threshold 256 MiB and a fixed mmap threshold of 32 MiB (mallopt), process-wide: memory
/// once touched stays mapped, so a steady allocation pattern stops faulting after warm-up.
/// Call at the start of main, before threads. Returns false if glibc refused a setting.
bool retain_freed_heap() noexcept;

}  // namespace zenith::process
