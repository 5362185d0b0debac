// What the 10 ms loop tells the fault log (fault_log.hpp): plain records in a fixed
// single-producer/single-consumer ring, pushed without allocating, locking or a system call; a
// full ring refuses the record and counts it, so that the log can say how many it lost.
// FaultWatch derives the records from the core after each cycle: a fault that latched (with
// its sources and the reaction then in force), faults a reset cleared, a refused reset.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

namespace zenith::ctl {

class AcuCore;

enum class FaultEventKind : std::uint8_t {
  kLatched,       ///< fault: the bit that latched (AcuStatus.faults)
  kCleared,       ///< faults: the bits a fault reset cleared
  kResetRefused,  ///< text: why (static text)
  kSyncLate,      ///< value: ns after its deadline on the bus, -1 never; count: late so far
};

struct FaultEvent {
  FaultEventKind kind = FaultEventKind::kLatched;
  std::uint8_t reaction = 0;  ///< ctl::Reaction in force after the cycle
  std::uint8_t sources = 0;   ///< supervision: legs (bit i) or node slots (bit slot)
  std::uint32_t faults = 0;
  std::uint32_t cob_id = 0;  ///< foreign_rpdo: the identifier of the other master's frame
  std::int64_t t_ns = 0;     ///< the cycle's time on the bus clock
  std::uint64_t cycle = 0;
  std::int64_t value = 0;
  std::uint64_t count = 0;
  const char* text = "";  ///< static text only: it is read on another thread
};

class FaultEventRing {
 public:
  static constexpr std::size_t kCapacity = 256;

  /// Producer (the loop). False, and counted, when full.
  bool push(const FaultEvent& event) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_.load(std::memory_order_acquire) >= kCapacity) {
      lost_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    slots_[tail % kCapacity] = event;
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }
  /// Consumer (the log's thread). False when empty.
  bool pop(FaultEvent& out) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_.load(std::memory_order_acquire)) return false;
    out = slots_[head % kCapacity];
    head_.store(head + 1, std::memory_order_release);
    return true;
  }
  std::uint64_t lost() const noexcept { return lost_.load(std::memory_order_relaxed); }

 private:
  std::array<FaultEvent, kCapacity> slots_{};
  alignas(64) std::atomic<std::uint64_t> head_{0};
  alignas(64) std::atomic<std::uint64_t> tail_{0};
  std::atomic<std::uint64_t> lost_{0};
};

/// Compares the core with the last cycle and pushes what changed. Loop thread; never allocates.
class FaultWatch {
 public:
  /// A late SYNC is logged at most once per this much bus time (with the count since).
  static constexpr std::int64_t kSyncLateLogEveryNs = 1'000'000'000;

  void after_cycle(const AcuCore& core, std::uint64_t cycle, FaultEventRing& ring) noexcept;
  /// `delay_ns`: the SYNC's end of transmission after its deadline, -1 when it was not on the
  /// bus within its cycle; `count`: late SYNCs so far.
  void sync_late(std::int64_t t_ns, std::uint64_t cycle, std::int64_t delay_ns, std::uint64_t count,
                 FaultEventRing& ring) noexcept;

 private:
  std::uint32_t faults_ = 0;
  bool reset_pending_ = false;
  bool sync_late_logged_ = false;
  std::int64_t sync_late_logged_ns_ = 0;
};

}  // namespace zenith::ctl
