// Where virtual-time cases run: a slot of the machine's CPUs per case, machine-wide.
//
// A case's participants take turns on one timeline. On two CPUs of its own the one waiting for
// its turn spins, so that a hand-over costs 0.3 µs instead of a context switch; pinned to one
// CPU it yields the CPU to the one whose turn it is (doorbell.hpp). Two cases on the same CPUs, both
// spinning, ran at 9-17x each, their spinners taking the CPU from each other's next
// participant. So each case takes a slot: `width` CPUs of those this process may use, each
// CPU's lock (flock) in a folder every zenith-bench on the machine shares, held while the case
// runs (its calibration passes and compared cases included) and freed when it ends or its
// process dies. A slot narrower than the machine pins the case to its CPUs (the worker thread
// pins itself; the case's bus, plant and controller inherit its affinity at fork). A case
// waits for a free slot. Which width is faster depends on the machine: docs/bench.md, "CPU
// slots".
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace zenith::bench {

/// The CPUs this process may run on, in order.
std::vector<int> allowed_cpus();

/// The slots of a machine with these CPUs: consecutive groups of `width` (the CPUs left over
/// stay free; fewer CPUs than `width`: one slot of them all).
std::vector<std::vector<int>> cpu_slots(const std::vector<int>& cpus, std::size_t width = 2);

/// Where the slots' lock files are: $ZENITH_CPU_SLOTS_DIR, else /tmp/zenith-cpu-slots.
std::filesystem::path cpu_slot_dir();

/// Pins the calling thread to `cpus`; empty on success, else why not.
std::string pin_this_thread(const std::vector<int>& cpus);

/// Puts the calling thread (and what it starts from now on) under SCHED_BATCH: a participant
/// it wakes then does not preempt it, so a hand-over on one CPU is one context switch, not two
/// (docs/bench.md, "CPU slots"). Virtual time only: no deadline depends on it. Empty on
/// success, else why not.
std::string batch_this_thread();

/// A slot held (its lock file's flock); freed by the destructor.
class CpuSlot {
 public:
  /// Asked every 5 ms while a slot is not free, with the rounds waited so far (1 first):
  /// false gives up (the slot is then not held).
  using KeepWaiting = std::function<bool(int rounds)>;

  /// Takes the first free slot of `slots` in `dir`, waiting for one. Throws std::runtime_error
  /// naming the file when a lock cannot be made.
  CpuSlot(const std::filesystem::path& dir, const std::vector<std::vector<int>>& slots,
          const KeepWaiting& keep_waiting = {});
  /// Takes slot `only` of `slots`, waiting for it (a real-time case takes every slot so, in
  /// order: the machine is its alone; never a cycle, as no waiter for a free slot holds one).
  CpuSlot(const std::filesystem::path& dir, const std::vector<std::vector<int>>& slots, int only,
          const KeepWaiting& keep_waiting = {});
  ~CpuSlot();
  CpuSlot(const CpuSlot&) = delete;
  CpuSlot& operator=(const CpuSlot&) = delete;

  bool held() const noexcept { return held_.load(); }
  /// Frees it now (once; any thread); the destructor then has nothing left to do.
  void release() noexcept;
  int index() const noexcept { return index_; }
  const std::vector<int>& cpus() const noexcept { return cpus_; }

 private:
  std::atomic<bool> held_{false};
  std::vector<int> fds_;  ///< the lock file of each of its CPUs
  int index_ = -1;
  std::vector<int> cpus_;
};

}  // namespace zenith::bench
