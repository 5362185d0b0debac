// A single-producer single-consumer ring of fixed-size, trivially copyable entries in shared
// memory (the shared virtual-time timeline's transmit and receive queues). Never allocates,
// never blocks: a push that does not fit returns false. The indices count entries since the
// start (64-bit, never wrap); an impossible pair (tail behind head, or more than N apart) reads
// as empty, so a scribbled index cannot make a reader leave the array.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace zenith::can::sim {

template <typename T, std::size_t N>
struct PodRing {
  static_assert(std::is_trivially_copyable_v<T>);
  static_assert(N >= 2 && (N & (N - 1)) == 0, "a power of two");

  alignas(64) std::atomic<std::uint64_t> head{0};  ///< consumer: entries taken
  alignas(64) std::atomic<std::uint64_t> tail{0};  ///< producer: entries published
  // Raw bytes, not T[N]: constructing the arena must not touch every page of every queue.
  alignas(64) unsigned char storage[sizeof(T) * N];

  bool push(const T& v) noexcept {
    const std::uint64_t t = tail.load(std::memory_order_relaxed);
    const std::uint64_t h = head.load(std::memory_order_acquire);
    if (t - h >= N) return false;
    std::memcpy(storage + (t & (N - 1)) * sizeof(T), &v, sizeof(T));
    tail.store(t + 1, std::memory_order_release);
    return true;
  }
  /// Copies the oldest entry without taking it; false when empty.
  bool peek(T& out) const noexcept {
    const std::uint64_t h = head.load(std::memory_order_relaxed);
    const std::uint64_t t = tail.load(std::memory_order_acquire);
    if (t == h || t - h > N) return false;
    std::memcpy(&out, storage + (h & (N - 1)) * sizeof(T), sizeof(T));
    return true;
  }
  /// Takes the entry peek() returned.
  void pop_front() noexcept {
    head.store(head.load(std::memory_order_relaxed) + 1, std::memory_order_release);
  }
  bool pop(T& out) noexcept {
    if (!peek(out)) return false;
    pop_front();
    return true;
  }
  std::size_t size() const noexcept {
    const std::uint64_t t = tail.load(std::memory_order_acquire);
    const std::uint64_t h = head.load(std::memory_order_acquire);
    return t - h > N ? 0 : static_cast<std::size_t>(t - h);
  }
  bool empty() const noexcept { return size() == 0; }
  /// Only while neither side uses it (a slot being handed to a new client).
  void reset() noexcept {
    head.store(0, std::memory_order_relaxed);
    tail.store(0, std::memory_order_relaxed);
  }
};

}  // namespace zenith::can::sim
