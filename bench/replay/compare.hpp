// The recorded controller's cycles against the replayed controller's: cycle k of one against
// cycle k of the other, counted from each side's first SYNC. Per signal the largest difference
// and where; overall the first cycle where a signal is out of tolerance.
//
// Signals, in this order (also the tie-break when two diverge in the same cycle):
//   "sync.time_ns"        SYNC k's time after SYNC 0: recorded minus replayed
//   "driveN.target_pu"    the target position of drive N (leg N), |recorded − replayed|
//   "driveN.controlword"  the controlword of drive N under the mask: equal or not
// A drive output present on one side only is a divergence of both of that drive's signals,
// except in the last cycle of either side: it has no closing SYNC, so the log or the replay may
// have ended before the controller sent it.
//
// Cycle counts: the common prefix is compared. The replay may stop a cycle early or late, so
// counts that differ by at most Tolerances::cycle_count_slack (1) still agree; beyond that the
// first cycle missing on one side is the divergence (signal "cycles").
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "bench/replay/cycles.hpp"

namespace zenith::bench::replay {

struct Tolerances {
  std::int32_t target_pu = 0;               ///< largest |difference| that agrees
  std::uint16_t controlword_mask = 0xFFFF;  ///< bits compared
  /// Largest |difference| of SYNC k's time after SYNC 0 (the SYNC timing, cumulative).
  std::int64_t sync_period_ns = 50'000;
  std::size_t cycle_count_slack = 1;  ///< cycle counts may differ by this much at the end
  /// Per-drive overrides (legs 1..3) of target_pu and controlword_mask.
  std::array<std::optional<std::int32_t>, can::kLegCount> drive_target_pu{};
  std::array<std::optional<std::uint16_t>, can::kLegCount> drive_controlword_mask{};

  std::int32_t target_pu_of(int leg) const;          ///< leg 1..3
  std::uint16_t controlword_mask_of(int leg) const;  ///< leg 1..3
};

/// Applies "key=value[,key=value...]" on top of `base`. Keys: target_pu, controlword_mask,
/// sync_ns, cycles (the count slack), and driveN.target_pu, driveN.controlword_mask (N = 1..3).
/// Values are non-negative integers, decimal or 0x hex. Throws std::invalid_argument naming the
/// item and what is wrong, e.g. "tolerance 'target_pu=-5': '-5' is not a non-negative integer".
Tolerances parse_tolerance(std::string_view spec, Tolerances base = {});

struct SignalDiff {
  std::string signal;          ///< "drive1.target_pu", "drive2.controlword", "sync.time_ns"
  double max_abs_diff = 0;     ///< over cycles with the value on both sides (controlword: masked)
  std::int64_t at_cycle = -1;  ///< where max_abs_diff is first reached; -1 when never above 0
  std::int64_t at_recorded_ns = 0;        ///< the recorded SYNC time of at_cycle (log time)
  std::size_t cycles_over_tolerance = 0;  ///< including missing_cycles
  std::size_t missing_cycles = 0;         ///< the value on one side only
  std::optional<std::int64_t> first_over_cycle;
  double tolerance = 0;         ///< the bound compared against (controlword: 0, under `mask`)
  std::uint16_t mask = 0xFFFF;  ///< controlword signals
  /// The two values at at_cycle (sync.time_ns: the times after SYNC 0).
  std::optional<std::int64_t> recorded_at_max, replayed_at_max;
};

struct Comparison {
  std::optional<std::int64_t> first_divergent_cycle;
  /// The recorded SYNC time of that cycle (log time); for a cycle only the replay has, its
  /// SYNC moved onto the log's clock.
  std::int64_t first_divergent_ns = 0;
  std::string first_divergent_signal;  ///< a signal's name, or "cycles"
  /// At the first divergence: the difference (0 when a value is missing) and the two values
  /// (nullopt: missing on that side); for "cycles", the difference and the two cycle counts.
  double first_divergent_diff = 0;
  std::optional<std::int64_t> first_divergent_recorded, first_divergent_replayed;
  std::vector<SignalDiff> signals;
  std::size_t recorded_cycles = 0, replayed_cycles = 0, compared_cycles = 0;
  bool agree = true;
  Tolerances tolerances;
};

Comparison compare(const std::vector<ControllerCycle>& recorded,
                   const std::vector<ControllerCycle>& replayed, const Tolerances& tolerances = {});

/// One JSON object: agree, the three counts, first_divergence (null or {cycle, recorded_ns,
/// signal, diff, recorded, replayed}), signals [...], tolerances {...}.
std::string to_json(const Comparison& comparison);

/// One paragraph for the console: "outputs agree over 1234 cycles" or "first divergence at
/// cycle 512 (5.120 s): drive2.target_pu differs by 1830 pu (tolerance 0); ...".
std::string describe(const Comparison& comparison);

}  // namespace zenith::bench::replay
