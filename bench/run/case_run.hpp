// Running one test case: its processes (case_session.hpp), the trajectory as commands, the
// case's bus and controller faults, then the evidence (case_artifacts.hpp), the metrics
// (case_metrics.hpp) and the verdict against the case's criteria (case_verdict.hpp).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bench/cases/test_case.hpp"
#include "bench/run/os_floor.hpp"
#include "bench/run/process_memory.hpp"

namespace zenith::bench {

struct RunOptions {
  std::string controller_path;  ///< the controller binary under test
  std::string plant_path;
  std::string canbus_path;
  std::string calibrate_path;  ///< zenith-calibrate, for `calibration: run`
  std::string rotctld_path;    ///< zenith-rotctld, for a case's `rotctld:`
  /// Where `calibration: run` keeps what it made; empty: default_calibration_cache().
  std::filesystem::path calibration_cache;
  std::filesystem::path out_dir;  ///< the case's private run directory (created)
  int dds_domain = 0;             ///< 0: lease a free one (tools/dds/domain_lease.hpp)
  std::optional<TimeMode> time;   ///< overrides the case's time mode
  std::string bus = "sim";        ///< "sim" (a private built-in bus) or "socketcan:IFACE"
  /// Windows other cases' comparisons need this case's metrics over (CaseOutcome::windows).
  std::vector<Window> extra_windows;
  /// Called once the case is recorded, as its processes are told to end (their DDS goodbyes,
  /// mostly waiting) and the bench writes and judges: the campaign frees the case's CPU slot
  /// and the next case starts meanwhile.
  std::function<void()> recorded;
};

struct CriterionResult {
  std::string metric;
  std::string req;    ///< the requirement it checks (the criterion's `req`), empty if none
  std::string bound;  ///< "max" or "min"
  double limit = 0;
  double value = 0;
  bool passed = false;
  bool available = true;  ///< false: the metric could not be computed in this case
  // A comparison criterion: value = this case's metric / the other case's (bound "max_ratio"
  // or "min_ratio", limit the ratio).
  std::string against;
  double own_value = 0;
  double other_value = 0;
  // A Monte Carlo case's criterion: the statistic across the draws ("max", "p95", "mean" or
  // "min") that `value` is, and each draw's value in draw order (NaN: none).
  std::string over_draws;
  std::vector<double> draw_values;
  OverDraws statistic = OverDraws::kWorst;  ///< the criterion's over_draws (folding draws)
};

/// kSkipped: not run, and why (CaseOutcome::skip_reason): a case that needs real time under
/// `--time virtual`. Not a failure. kXfail: failed as its `xfail` expects (not a failure of the
/// campaign); kXpass: passed although expected to fail (its xfail should go).
/// kInterrupted: stopped short by SIGINT or SIGTERM to the bench: no verdict, but what it
/// recorded is on disk.
enum class Verdict { kPass, kFail, kError, kSkipped, kXfail, kXpass, kInterrupted };
const char* to_string(Verdict verdict) noexcept;

/// Where a case's wall time went, seconds: each phase in the order it runs; their sum is the
/// case's wall_s but for the bench's own bookkeeping between them, and for the three phases
/// after the drain, which run side by side (shutdown, write, judge).
struct CasePhases {
  double calibrate_s = 0;  ///< `calibration: run`: the procedure, or the cache's copy
  double prepare_s = 0;    ///< the run folder's inputs, a DDS domain
  double start_s = 0;      ///< the bus, the plant and the controller started and joined
  double run_s = 0;        ///< the case's duration, commanded and recorded
  double drain_s = 0;      ///< the last samples in flight taken
  double shutdown_s = 0;   ///< the processes ended (beside write and judge: see case_run.cpp)
  double write_s = 0;      ///< telemetry.csv, truth.csv, bus.log (beside judge)
  double judge_s = 0;      ///< metrics, coverage and criteria
  CasePhases& operator+=(const CasePhases& o) noexcept;
};

/// "start 0.21 s, run 0.46 s, ...": the phases that took time, in their order (--timings).
std::string phases_text(const CasePhases& phases);

struct CaseOutcome {
  std::string name;
  Verdict verdict = Verdict::kError;
  std::map<std::string, double> metrics;
  std::vector<CriterionResult> criteria;
  std::string error;        ///< why the case could not run (verdict error)
  std::string skip_reason;  ///< why it was not run (verdict skipped)
  std::string xfail;        ///< the case's expected-failure reason (verdicts xfail, xpass)
  int attempts = 1;         ///< real time: runs made (the others' OS floor stalled; notes say)
  double wall_s = 0;
  /// When the case began and ended (UTC, ISO 8601 with milliseconds): that no real-time case
  /// overlapped another can be checked from summary.json.
  std::string started_utc, ended_utc;
  CasePhases phases;  ///< of wall_s, phase by phase (a Monte Carlo case: its draws' sums)
  std::string time;   ///< "virtual" or "realtime"
  std::string bus;    ///< "sim" or "socketcan:IFACE"
  /// The metrics over each of RunOptions::extra_windows.
  std::vector<std::pair<Window, std::map<std::string, double>>> windows;
  /// The pointing figures the console shows: over the window of the case's first pointing
  /// criterion (the part of the case it judges; an acquisition slew is outside it), over the
  /// whole case when that criterion has no window; NaN in a case without pointing criteria.
  double pointing_rms_deg = std::numeric_limits<double>::quiet_NaN();
  double pointing_max_deg = std::numeric_limits<double>::quiet_NaN();
  std::optional<Window> pointing_window;
  /// What the run kept when it was not everything (the case's record:, case_record.hpp).
  std::optional<CaseRecord> record;
  std::vector<std::string> notes;   ///< what happened that the metrics do not say
  std::optional<OsFloor> os_floor;  ///< real time: cyclictest beside the controller
  /// Each process's memory over the run (CaseSession::memory), by name.
  std::vector<std::pair<std::string, MemoryTrace>> memory;
  // A draw of a Monte Carlo case: its index, plant seed and folder (in the case's folder).
  int draw = -1;
  std::int64_t plant_seed = -1;
  std::string folder;
  // A Monte Carlo case: the draws asked for, the seed, and each draw's own outcome (judged on
  // the case's bounds); `criteria` then bound statistics across them, and `metrics` is empty.
  int monte_carlo_draws = 0;
  std::int64_t monte_carlo_seed = 0;
  std::vector<CaseOutcome> draws;
};

/// Runs a case. Never throws: set-up failures give verdict error with the reason.
CaseOutcome run_case(const TestCase& test_case, const RunOptions& options);

/// A case with `xfail`: fail becomes xfail, pass xpass (error and skipped stay). After the
/// comparisons, which can turn a pass into a fail.
void apply_expected_failure(const TestCase& test_case, CaseOutcome& outcome);

}  // namespace zenith::bench
