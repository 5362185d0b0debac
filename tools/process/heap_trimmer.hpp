// Bounding what the allocator keeps: a housekeeping thread that gives freed heap pages back
// to the kernel once the process's resident memory has grown a set amount since the last trim.
//
// Why: retain_freed_heap keeps freed memory mapped so that the DDS threads' steady
// allocate-here, free-there pattern stops faulting after warm-up. Over hours the arenas'
// free pages drift (fragmentation) and touch fresh pages now and then: 0.4 to 2.4 MB an hour
// in the controller under the soak's fault timeline (docs/soak.md), with a live heap that stays
// flat. A trim only when the growth passes `slack_bytes` bounds that, and costs a few page
// faults per trim, not one per sample as glibc's own trimming did.
//
// One malloc arena for the whole process (M_ARENA_MAX 1): malloc_trim releases the free pages
// inside every arena but the top of the main arena's only, and a thread arena's top is where a
// drifting heap grows. The threads that allocate are the DDS ones; the loop never does, so the
// one arena's lock costs it nothing.
//
// Only for processes whose memory is not locked: madvise cannot release locked pages, and a
// real-time process prefaults its heap once instead.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <thread>

namespace zenith::process {

struct HeapTrimmerOptions {
  std::chrono::milliseconds period{500};  ///< how often the thread looks at the resident size
  std::size_t slack_bytes = 1u << 20;     ///< growth since the last trim that starts a trim
};

struct HeapTrimmerStats {
  std::uint64_t checks = 0;
  std::uint64_t trims = 0;
  std::uint64_t released_bytes = 0;  ///< resident bytes before the trims less after them
};

/// The process's resident size (VmRSS) from /proc/self/statm; 0 if it cannot be read.
std::size_t resident_bytes() noexcept;

/// The decision, apart from the thread: trim when the resident size is `slack` above the
/// size after the last trim (the baseline).
constexpr bool trim_due(std::size_t resident, std::size_t baseline, std::size_t slack) noexcept {
  return resident > baseline && resident - baseline >= slack;
}

/// "PROGRAM: heap: N trims gave back K kB (C checks)" on stderr, for a program's end summary.
void print_heap_trims(const char* program, const HeapTrimmerStats& stats);

class HeapTrimmer {
 public:
  /// Sets one arena and starts the thread; its first look sets the baseline. Construct it
  /// before the process starts other threads (a thread keeps the arena it first allocated in).
  explicit HeapTrimmer(HeapTrimmerOptions options = {});
  ~HeapTrimmer();  ///< stops and joins the thread
  HeapTrimmer(const HeapTrimmer&) = delete;
  HeapTrimmer& operator=(const HeapTrimmer&) = delete;

  HeapTrimmerStats stats() const noexcept;

  /// One look, as the thread makes it each period: trims if due, then takes the resident size
  /// after it as the new baseline (so growth outside the heap, which a trim cannot return,
  /// does not start a trim every period). True when it trimmed. Serialised with the thread's.
  bool check_once() noexcept;

 private:
  void run() noexcept;

  HeapTrimmerOptions options_;
  std::mutex check_mutex_;
  std::size_t baseline_ = 0;  // guarded by check_mutex_
  std::atomic<std::uint64_t> checks_{0}, trims_{0}, released_{0};
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace zenith::process
