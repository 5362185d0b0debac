// Publishing from a real-time path without blocking: publish() copies the sample into a
// preallocated single-producer ring and returns; a thread of its own hands the samples to
// dds_write. A full ring refuses the sample and counts it (the sequence numbers inside the
// samples let the reader see the gap too). Nothing on the publish() path allocates, locks or
// makes a system call unless the writer thread is asleep.
#pragma once

#include <dds/dds.h>
#include <linux/futex.h>
#include <sys/mman.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <ctime>
#include <new>
#include <thread>
#include <type_traits>

namespace zenith::dds {

struct AsyncWriterStats {
  std::uint64_t published = 0;     ///< accepted into the ring
  std::uint64_t written = 0;       ///< handed to DDS successfully
  std::uint64_t dropped_full = 0;  ///< refused: the ring was full
  std::uint64_t write_errors = 0;  ///< dds_write failed (timeout or error)
  std::uint64_t abandoned = 0;     ///< still queued when the owner gave up on them (finish())
  std::uint64_t drains = 0;        ///< rounds that took samples from the ring
};

/// What is left of `timeout` that began at `deadline - timeout`, never negative.
inline std::chrono::milliseconds time_left(std::chrono::steady_clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
      deadline - std::chrono::steady_clock::now());
  return left.count() > 0 ? left : std::chrono::milliseconds(0);
}

enum class DrainMode : std::uint8_t {
  kThread,  ///< a thread drains the ring (production)
  kManual,  ///< the owner calls drain() (tests and single-threaded tools)
};

/// The ring's slots: an anonymous mapping, zero (value-initialized, for the C structs the
/// writers carry) and populated in one call, on huge pages where the kernel has them. In a
/// vector the zero-filling faulted them in page by page: a truth ring of 8192 samples is 1 000
/// pages, and a page fault costs 8-10 µs here, most of it the trap.
template <class T>
class RingSlots {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_default_constructible_v<T>,
                "zero bytes are a value-initialized sample");

 public:
  explicit RingSlots(std::size_t n) : n_(n), bytes_(page_round(n * sizeof(T))) {
    void* p = ::mmap(nullptr, bytes_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
    (void)::madvise(p, bytes_, MADV_HUGEPAGE);
    // Linux 5.14 on; before it (or if refused) the pages fault in as the ring is used.
    (void)::madvise(p, bytes_, MADV_POPULATE_WRITE);
    data_ = static_cast<T*>(p);
  }
  ~RingSlots() { ::munmap(data_, bytes_); }
  RingSlots(const RingSlots&) = delete;
  RingSlots& operator=(const RingSlots&) = delete;

  T& operator[](std::size_t i) noexcept { return data_[i]; }
  std::size_t size() const noexcept { return n_; }

 private:
  static std::size_t page_round(std::size_t bytes) {
    const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
    return (std::max<std::size_t>(bytes, 1) + page - 1) / page * page;
  }
  std::size_t n_;
  std::size_t bytes_;
  T* data_ = nullptr;
};

template <class T>
class AsyncWriter {
 public:
  /// `writer` is a DDS data writer of T; the ring holds `capacity` samples (rounded up to a
  /// power of two). With `wake_batch` > 1 the thread is woken only once that many samples
  /// wait, or 5 ms of wall time after it last looked (flush() and the destructor take the rest
  /// at once): one wake-up and one drain per batch instead of per sample, for runs in virtual
  /// time, where a cycle takes microseconds and a thread wake-up costs as much as the cycle.
  AsyncWriter(dds_entity_t writer, std::size_t capacity, DrainMode mode = DrainMode::kThread,
              std::size_t wake_batch = 1)
      : writer_(writer),
        slots_(round_up_pow2(capacity)),
        mask_(slots_.size() - 1),
        // At most half the ring, so that the thread is at work well before the ring fills.
        wake_batch_(
            std::clamp<std::size_t>(wake_batch, 1, std::max<std::size_t>(1, slots_.size() / 2))) {
    if (mode == DrainMode::kThread) thread_ = std::thread([this] { run(); });
  }

  ~AsyncWriter() {
    stop_.store(true, std::memory_order_seq_cst);
    wake();
    if (thread_.joinable()) thread_.join();
  }

  AsyncWriter(const AsyncWriter&) = delete;
  AsyncWriter& operator=(const AsyncWriter&) = delete;

  /// Single producer. False (and counted) when the ring is full.
  bool publish(const T& sample) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_.load(std::memory_order_acquire) > mask_) {
      dropped_full_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    slots_[tail & mask_] = sample;
    tail_.store(tail + 1, std::memory_order_seq_cst);
    published_.fetch_add(1, std::memory_order_relaxed);
    if (sleeping_.load(std::memory_order_seq_cst) &&
        tail + 1 - head_.load(std::memory_order_relaxed) >= wake_batch_) {
      wake();
    }
    return true;
  }

  /// Writes everything queued, then flushes the writer (under set_write_batching the round
  /// crosses in one message); returns how many samples it took from the ring. kManual only, or
  /// from the thread itself.
  std::size_t drain() noexcept {
    std::size_t n = 0;
    for (;;) {
      const std::uint64_t head = head_.load(std::memory_order_relaxed);
      if (head == tail_.load(std::memory_order_acquire)) {
        if (n > 0) dds_write_flush(writer_);
        return n;
      }
      if (abandon_.load(std::memory_order_relaxed)) {
        const std::uint64_t tail = tail_.load(std::memory_order_acquire);
        abandoned_.fetch_add(tail - head, std::memory_order_relaxed);
        head_.store(tail, std::memory_order_release);
        continue;
      }
      if (dds_write(writer_, &slots_[head & mask_]) == DDS_RETCODE_OK) {
        written_.fetch_add(1, std::memory_order_relaxed);
      } else {
        write_errors_.fetch_add(1, std::memory_order_relaxed);
      }
      head_.store(head + 1, std::memory_order_release);
      if (n++ == 0) drains_.fetch_add(1, std::memory_order_relaxed);
    }
  }

  /// Waits until the ring is empty and every reader acknowledged (or the timeout passed).
  /// True when both happened.
  bool flush(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    if (thread_.joinable()) wake();  // a batch may be short of wake_batch
    while (head_.load(std::memory_order_acquire) != tail_.load(std::memory_order_acquire)) {
      if (!thread_.joinable()) drain();
      if (std::chrono::steady_clock::now() >= deadline) return false;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    return dds_wait_for_acks(writer_, DDS_MSECS(time_left(deadline).count())) == DDS_RETCODE_OK;
  }

  /// The end of the stream: flush(timeout), and when that fails, what is still queued is
  /// abandoned (counted, not written). Without it a process whose reader died unannounced (a
  /// killed bench) wrote out its whole ring, each dds_write waiting out the writer's
  /// max_blocking_time for acknowledgements that never came, until the reader's lease
  /// expired; a bench started meanwhile in the same domain kept it going. True when all was
  /// delivered and acknowledged.
  bool finish(std::chrono::milliseconds timeout) {
    if (flush(timeout)) return true;
    abandon_.store(true, std::memory_order_relaxed);
    if (!thread_.joinable()) {
      drain();
      return false;
    }
    // The thread counts them once its dds_write in progress returns (max_blocking_time at
    // most); waited for, so that stats() counts them.
    wake();
    while (head_.load(std::memory_order_acquire) != tail_.load(std::memory_order_acquire)) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    return false;
  }

  AsyncWriterStats stats() const noexcept {
    return {published_.load(std::memory_order_relaxed),
            written_.load(std::memory_order_relaxed),
            dropped_full_.load(std::memory_order_relaxed),
            write_errors_.load(std::memory_order_relaxed),
            abandoned_.load(std::memory_order_relaxed),
            drains_.load(std::memory_order_relaxed)};
  }

  std::size_t capacity() const noexcept { return slots_.size(); }
  std::size_t wake_batch() const noexcept { return wake_batch_; }

 private:
  static std::size_t round_up_pow2(std::size_t n) {
    std::size_t p = 1;
    while (p < n) p <<= 1;
    return p;
  }

  void wake() noexcept {
    sleeping_.store(false, std::memory_order_seq_cst);
    signal_.fetch_add(1, std::memory_order_seq_cst);
    ::syscall(SYS_futex, &signal_, FUTEX_WAKE_PRIVATE, 1, nullptr, nullptr, 0);
  }

  // Sleeps until wake() or, when batching, kBatchWaitMs of wall time: a run that stalls (or
  // ends) must not keep its last samples back, and publish() does not wake the thread for
  // them. (Waking it for the first sample of a batch would double the wake-ups.)
  void sleep(std::uint32_t seen) noexcept {
    timespec timeout{0, kBatchWaitMs * 1'000'000L};
    ::syscall(SYS_futex, &signal_, FUTEX_WAIT_PRIVATE, seen, wake_batch_ > 1 ? &timeout : nullptr,
              nullptr, 0);
  }

  void run() noexcept {
    for (;;) {
      drain();
      const std::uint32_t seen = signal_.load(std::memory_order_seq_cst);
      sleeping_.store(true, std::memory_order_seq_cst);
      // Dekker-style re-check: either publish() sees sleeping_ and wakes us, or we see its tail
      // (a batch's worth of it; less stays for the next wake-up, flush() or the destructor).
      const std::uint64_t waiting =
          tail_.load(std::memory_order_seq_cst) - head_.load(std::memory_order_relaxed);
      if (waiting >= wake_batch_ || (waiting > 0 && stop_.load(std::memory_order_seq_cst))) {
        sleeping_.store(false, std::memory_order_relaxed);
        continue;
      }
      if (stop_.load(std::memory_order_seq_cst)) break;
      sleep(seen);
    }
    drain();
  }

  static constexpr long kBatchWaitMs = 5;
  static_assert(sizeof(std::atomic<std::uint32_t>) == 4, "a futex word");

  dds_entity_t writer_;
  RingSlots<T> slots_;
  std::size_t mask_;
  std::size_t wake_batch_;
  alignas(64) std::atomic<std::uint64_t> head_{0};
  alignas(64) std::atomic<std::uint64_t> tail_{0};
  alignas(64) std::atomic<bool> sleeping_{false};
  std::atomic<std::uint32_t> signal_{0};
  std::atomic<bool> stop_{false};
  std::atomic<bool> abandon_{false};
  std::atomic<std::uint64_t> published_{0}, written_{0}, dropped_full_{0}, write_errors_{0},
      abandoned_{0}, drains_{0};
  std::thread thread_;
};

}  // namespace zenith::dds
