// The plant's fault timeline: faults from the config (and at run time from the bench) with a
// start and an optional end on the bus clock. The plant asks when the next change is due and
// pops the due transitions in order (at equal times: ends before starts, then in the order the
// faults were given), so that a run is deterministic.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "plant/faults/fault_kind.hpp"

namespace zenith::plant {

inline constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();

struct FaultSpec {
  FaultKind kind = FaultKind::kDropout;
  FaultTarget target{};
  std::int64_t start_ns = 0;
  std::int64_t end_ns = kNever;  ///< kNever: until the end of the run
  double value = 0.0;            ///< the kind's parameter (fault_kind.hpp), in its unit
  double value2 = 0.0;           ///< its second parameter (second_parameter()), if it has one
  int source_line = 0;           ///< where it was given (0: at run time)
};

struct FaultTransition {
  std::int64_t t_ns = 0;
  bool start = true;     ///< false: the fault ends
  std::uint32_t id = 0;  ///< index into faults(), stable
  const FaultSpec* fault = nullptr;
};

class FaultTimeline {
 public:
  FaultTimeline() = default;
  explicit FaultTimeline(std::vector<FaultSpec> faults);

  /// Adds a fault (run-time injection). A start in the past becomes now_ns. Allocates.
  void add(FaultSpec fault, std::int64_t now_ns);

  /// When the next transition is due; kNever when none is left.
  std::int64_t next_change_ns() const noexcept;
  /// The next transition due at or before now_ns, in order. False when none is due.
  bool pop_due(std::int64_t now_ns, FaultTransition& out) noexcept;

  const std::vector<FaultSpec>& faults() const noexcept { return faults_; }
  /// Bit per FaultKind with at least one active fault.
  std::uint32_t active_mask() const noexcept;
  bool active(std::uint32_t id) const noexcept { return active_[id] != 0; }

 private:
  struct Pending {
    std::int64_t t_ns;
    bool start;
    std::uint32_t id;
  };
  void schedule(std::uint32_t id);

  std::vector<FaultSpec> faults_;
  std::vector<Pending> pending_;  // sorted, the next at the back
  std::vector<std::uint8_t> active_;
  std::array<std::uint32_t, kFaultKindCount> active_per_kind_{};
};

}  // namespace zenith::plant
