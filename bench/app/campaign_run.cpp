// run_campaign (campaign.hpp): the cases' runs on the workers, each recorded on disk as it
// finishes, then the comparisons between cases and the Monte Carlo draws folded into their cases.
#include <fmt/chrono.h>
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "bench/app/campaign.hpp"
#include "bench/run/atomic_file.hpp"
#include "bench/run/bus_choice.hpp"
#include "bench/run/case_slots.hpp"
#include "bench/run/comparisons.hpp"
#include "bench/run/interrupt.hpp"
#include "bench/run/monte_carlo.hpp"
#include "bench/run/outcome_json.hpp"
#include "bench/run/placement.hpp"
#include "bench/run/summary_json.hpp"

namespace zenith::bench {
namespace {

const char* time_name(TimeMode m) { return m == TimeMode::kVirtual ? "virtual" : "realtime"; }

std::string utc_now() {
  const auto now = std::chrono::system_clock::now();
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  return fmt::format("{:%Y-%m-%dT%H:%M:%S}.{:03d}Z",
                     fmt::gmtime(std::chrono::system_clock::to_time_t(now)), ms);
}

// A run's outcome as its case expects it (an xfail case's failure is `xfail`); a Monte Carlo
// draw has no expectation of its own.
CaseOutcome as_expected(const TestCase& c, CaseOutcome r) {
  apply_expected_failure(c, r);
  return r;
}

// The metrics of the criteria a run failed, "a, b".
std::string failed_metrics(const CaseOutcome& r) {
  std::string failing;
  for (const auto& cr : r.criteria) {
    if (!cr.passed) failing += (failing.empty() ? "" : ", ") + cr.metric;
  }
  return failing;
}

// The runs of a campaign (one per case, a Monte Carlo case's draws each a run) and their
// outcomes, which the workers fill and record on disk.
class CampaignRuns {
 public:
  /// `windows`: those of comparison_windows over the whole campaign, parallel to `cases` (a
  /// shard runs part of it; the comparisons may be another shard's cases').
  CampaignRuns(const std::vector<TestCase>& cases, const CampaignOptions& options,
               std::vector<std::vector<Window>> windows)
      : cases_(cases),
        options_(options),
        outcomes_(cases.size()),
        windows_(std::move(windows)),
        finished_(cases.size(), false) {
    create_out_dir(options.out_dir);
  }

  /// `placement`: where the worker runs it (empty: unpinned); `recorded`:
  /// RunOptions::recorded.
  void run_and_record(std::size_t i, const std::string& placement = {},
                      std::function<void()> recorded = {}) {
    run(i, std::move(recorded));
    if (!placement.empty() && outcomes_[i].verdict != Verdict::kSkipped) {
      outcomes_[i].notes.push_back(placement);
    }
    record(i);
  }

  std::vector<CaseOutcome>& outcomes() { return outcomes_; }
  /// A progress line of run i.
  void note(std::size_t i, const std::string& what) { say(i, what); }

 private:
  void run(std::size_t i, std::function<void()> recorded);
  CaseOutcome run_attempts(std::size_t i, const RunOptions& o, TimeMode time);
  void record(std::size_t i);
  void write_progress();
  void say(std::size_t i, const std::string& what);

  const std::vector<TestCase>& cases_;
  const CampaignOptions& options_;
  std::vector<CaseOutcome> outcomes_;
  const std::vector<std::vector<Window>> windows_;
  std::mutex console_;  ///< the console, and the record of which runs finished
  std::vector<bool> finished_;
};

// A progress line of run i: "zenith-bench: [3/12] home-hold" and `what`.
void CampaignRuns::say(std::size_t i, const std::string& what) {
  const std::lock_guard<std::mutex> lock(console_);
  fmt::print(stderr, "zenith-bench: [{}/{}] {}{}\n", i + 1, cases_.size(), cases_[i].name, what);
}

void CampaignRuns::run(std::size_t i, std::function<void()> recorded) {
  const TestCase& c = cases_[i];
  CaseOutcome& r = outcomes_[i];
  if (interrupted()) {  // not started: the campaign was cut short before it
    r.name = c.name;
    r.verdict = Verdict::kInterrupted;
    r.error = "not run: the campaign was interrupted";
    return;
  }
  RunOptions o = options_.run;
  o.out_dir = options_.out_dir / c.name;
  o.extra_windows = windows_[i];
  o.recorded = std::move(recorded);
  const TimeMode time = o.time.value_or(c.time);
  if (time == TimeMode::kVirtual) {
    if (const std::string why = needs_real_time(c); !why.empty()) {
      r.name = c.name;
      r.verdict = Verdict::kSkipped;
      r.time = time_name(time);
      r.skip_reason = fmt::format("needs real time: {}", why);
      r.started_utc = r.ended_utc = utc_now();
      say(i, fmt::format(": skipped, {}", r.skip_reason));
      return;
    }
  }
  std::string bus_reason;
  try {
    const BusChoice choice = choose_bus(options_.bus, time);
    o.bus = choice.bus;
    bus_reason = choice.reason;
  } catch (const std::exception& e) {
    r.name = c.name;
    r.error = e.what();
    r.started_utc = r.ended_utc = utc_now();
    return;
  }
  // A record that keeps less: say so before a long run starts.
  const std::string kept =
      (c.record.every_s ? fmt::format(", a sample kept per {} s", *c.record.every_s) : "") +
      std::string(c.record.bus_log ? "" : ", no bus.log");
  say(i, fmt::format(" ({:.0f} s {}, bus {}: {}{}) ...", c.duration_s, time_name(time), o.bus,
                     bus_reason, kept));
  const std::string started = utc_now();
  r = run_attempts(i, o, time);
  r.started_utc = started;
  r.ended_utc = utc_now();
  const std::string speed =
      r.phases.run_s > 0
          ? fmt::format(" ({:.0f} s of case time at {:.0f}x after {:.1f} s of start-up)",
                        c.duration_s, c.duration_s / r.phases.run_s,
                        r.phases.calibrate_s + r.phases.prepare_s + r.phases.start_s)
          : "";
  say(i, fmt::format(": {} in {:.1f} s{}{}{}", to_string(as_expected(c, r).verdict), r.wall_s,
                     speed, r.error.empty() ? "" : ": ", r.error));
  if (options_.timings) say(i, fmt::format(": phases: {}", phases_text(r.phases)));
}

// The case's runs: in real time, a failed run while the OS floor stalled does not count and
// the case runs again, up to the campaign's attempts; the notes say which runs were discarded.
CaseOutcome CampaignRuns::run_attempts(std::size_t i, const RunOptions& o, TimeMode time) {
  std::vector<std::string> discarded;
  for (int attempt = 1;; ++attempt) {
    CaseOutcome r = run_case(cases_[i], o);
    const std::string stall = stalled_floor(r);
    if (time != TimeMode::kRealtime || r.verdict != Verdict::kFail || stall.empty() ||
        attempt >= options_.realtime_attempts) {
      if (!stall.empty() && r.verdict == Verdict::kFail) {
        r.notes.push_back(
            fmt::format("the OS floor stalled in this run too ({}): its failure may be the "
                        "machine's",
                        stall));
      }
      r.attempts = attempt;
      r.notes.insert(r.notes.begin(), discarded.begin(), discarded.end());
      return r;
    }
    discarded.push_back(fmt::format("run {} did not count: it failed ({}) while {}", attempt,
                                    failed_metrics(r), stall));
    say(i, fmt::format(": {}; running it again", discarded.back()));
  }
}

// On disk as each case finishes: its result.json, and a summary.json of the finished ones that
// says the campaign is not complete (what a killed bench leaves).
void CampaignRuns::record(std::size_t i) {
  const std::lock_guard<std::mutex> lock(console_);
  finished_[i] = true;
  try {
    create_out_dir(options_.out_dir / cases_[i].name);
    write_case_result_json(options_.out_dir / cases_[i].name / "result.json",
                           as_expected(cases_[i], outcomes_[i]));
    // A shard's: the outcome whole, as it came, for the merge to judge with the others'.
    if (options_.shard) {
      write_outcome_json(options_.out_dir / cases_[i].name / "outcome.json", outcomes_[i]);
    }
  } catch (const WriteError& e) {
    outcomes_[i].verdict = Verdict::kError;
    outcomes_[i].error = e.what();
  }
  write_progress();
}

// The summary of the finished runs (console_ held).
void CampaignRuns::write_progress() {
  std::vector<CaseOutcome> done;
  CampaignProgress progress;
  progress.complete = false;
  progress.interrupted = interrupted();
  for (std::size_t k = 0; k < cases_.size(); ++k) {
    if (finished_[k]) {
      done.push_back(as_expected(cases_[k], outcomes_[k]));
    } else {
      progress.not_run.push_back(cases_[k].name);
    }
  }
  try {
    write_summary_json(options_.out_dir / "summary.json", done, options_.requirements, progress);
  } catch (const WriteError& e) {
    fmt::print(stderr, "zenith-bench: {}\n", e.what());
  }
}

// The CPUs a virtual-time case takes: `asked`, or by default the machine shared among the runs
// that can go at once (--jobs, else one per CPU): on two CPUs, two runs each pinned to its CPU,
// where its participants yield the CPU to each other, finish sooner than one at a time on both,
// and a run alone takes both, where they spin (docs/bench.md, "CPU slots").
std::size_t slot_width(int asked, int jobs, std::size_t virtual_runs) {
  if (asked > 0) return static_cast<std::size_t>(asked);
  const std::size_t cpus = std::max<std::size_t>(1, allowed_cpus().size());
  const std::size_t at_once = std::max<std::size_t>(
      1, std::min(virtual_runs, jobs > 0 ? static_cast<std::size_t>(jobs) : cpus));
  return std::max<std::size_t>(1, cpus / at_once);
}

// Virtual-time cases share the machine, --jobs at a time; real-time cases then run one at a
// time with nothing else of the bench beside them (their timing is theirs alone).
void run_all(const std::vector<TestCase>& cases, const CampaignOptions& options,
             CampaignRuns& runs) {
  std::vector<std::size_t> virtual_cases, realtime_cases;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const bool realtime = options.run.time.value_or(cases[i].time) == TimeMode::kRealtime;
    (realtime ? realtime_cases : virtual_cases).push_back(i);
  }
  std::atomic<std::size_t> next{0};
  const std::vector<int> cpus = allowed_cpus();
  const auto slots =
      cpu_slots(cpus, slot_width(options.cpus_per_case, options.jobs, virtual_cases.size()));
  // Two jobs per slot by default: while a case runs in it, the last one's end (its processes'
  // goodbyes, the writing and judging of its results) overlaps.
  const int jobs =
      std::min<int>(options.jobs > 0 ? options.jobs
                                     : static_cast<int>(2 * std::max<std::size_t>(1, slots.size())),
                    static_cast<int>(virtual_cases.size()));
  const auto dir = cpu_slot_dir();
  // Waiting for a slot: said once, after a second; an interrupted campaign stops waiting.
  const auto keep_waiting = [&](std::size_t i) {
    return [&runs, i](int rounds) {
      if (rounds == 200) {
        runs.note(i,
                  ": waiting for a CPU slot (other cases hold them, in this or another "
                  "zenith-bench; docs/bench.md, \"CPU slots\")");
      }
      return !interrupted();
    };
  };
  const auto worker = [&] {
    // Virtual time: the case's processes, started from this thread, inherit it.
    const std::string unbatched = batch_this_thread();
    for (std::size_t k = next++; k < virtual_cases.size(); k = next++) {
      const std::size_t i = virtual_cases[k];
      if (!options.cpu_slots) {
        runs.run_and_record(i, unbatched.empty() ? "" : "placement: " + unbatched);
        continue;
      }
      // A slot of the machine's for the case (case_slots.hpp); narrower than the machine, its
      // CPUs. Freed once the case's processes have ended: the next case starts while this
      // one's results are written and judged.
      CpuSlot slot(dir, slots, keep_waiting(i));
      std::string placement;
      const bool pinned = slot.held() && slot.cpus().size() < cpus.size();
      if (pinned) {
        const std::string refused = pin_this_thread(slot.cpus());
        placement = refused.empty()
                        ? fmt::format("placement: CPUs {} (slot {} of {})",
                                      cpu_list_text(slot.cpus()), slot.index() + 1, slots.size())
                        : fmt::format("placement: not pinned: {}", refused);
      }
      if (!unbatched.empty()) {
        placement += (placement.empty() ? "placement: " : "; ") + unbatched;
      }
      // Once recorded, the case's end (the processes' goodbyes, the writing and the judging)
      // may use every CPU: its participants, pinned at their start, are done taking turns.
      runs.run_and_record(i, placement, [&slot, &cpus, pinned] {
        slot.release();
        if (pinned) (void)pin_this_thread(cpus);
      });
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  for (const std::size_t i : realtime_cases) {
    // The machine to itself: every slot, taken in order.
    std::vector<std::unique_ptr<CpuSlot>> all;
    if (options.cpu_slots) {
      for (std::size_t s = 0; s < slots.size() && !interrupted(); ++s) {
        all.push_back(std::make_unique<CpuSlot>(dir, slots, static_cast<int>(s), keep_waiting(i)));
      }
    }
    runs.run_and_record(i);  // an interrupted one says so
  }
}

// The outcomes as their cases expect them; a case's result.json again where the comparisons may
// have changed its verdict since it was written.
void settle_outcomes(const std::vector<TestCase>& cases, const CampaignOptions& options,
                     std::vector<CaseOutcome>& folded) {
  for (std::size_t i = 0; i < cases.size(); ++i) {
    apply_expected_failure(cases[i], folded[i]);
    const auto dir = options.out_dir / folded[i].name;
    if (folded[i].monte_carlo_draws > 0 || !std::filesystem::is_directory(dir)) continue;
    try {
      write_case_result_json(dir / "result.json", folded[i]);
    } catch (const WriteError& e) {
      folded[i].verdict = Verdict::kError;
      folded[i].error = e.what();
    }
  }
}

// A shard's runs of the campaign, each recorded with its outcome.json, and its manifest. The
// outcomes are the runs' own (parallel to the shard's runs): the merge judges the rest.
std::vector<CaseOutcome> run_shard(const std::vector<TestCase>& cases,
                                   const ExpandedCampaign& expanded,
                                   const CampaignOptions& options) {
  std::vector<bool> realtime(expanded.runs.size());
  for (std::size_t i = 0; i < realtime.size(); ++i) {
    realtime[i] = options.run.time.value_or(expanded.runs[i].time) == TimeMode::kRealtime;
  }
  const std::vector<std::size_t> mine = shard_runs(expanded.runs, realtime, *options.shard);
  const std::vector<std::vector<Window>> all_windows = comparison_windows(expanded.runs);
  std::vector<TestCase> runs;
  std::vector<std::vector<Window>> windows;
  ShardManifest manifest;
  manifest.shard = *options.shard;
  for (const TestCase& c : cases)
    manifest.case_files.push_back(std::filesystem::absolute(c.source));
  manifest.max_draws = options.max_draws;
  manifest.seed = options.seed;
  if (options.run.time) {
    manifest.time = *options.run.time == TimeMode::kVirtual ? "virtual" : "realtime";
  }
  manifest.runs_total = expanded.runs.size();
  for (const std::size_t i : mine) {
    runs.push_back(expanded.runs[i]);
    windows.push_back(all_windows[i]);
    manifest.runs.push_back(expanded.runs[i].name);
  }
  fmt::print(stderr, "zenith-bench: shard {}: {} of the campaign's {} runs\n",
             to_string(*options.shard), runs.size(), expanded.runs.size());
  CampaignRuns shard(runs, options, std::move(windows));
  // Before the runs: a shard cut short still says what it was to run (the merge names the runs
  // without an outcome.json).
  write_shard_manifest(options.out_dir / "shard.json", manifest);
  run_all(runs, options, shard);
  std::vector<CaseOutcome> out = std::move(shard.outcomes());
  for (std::size_t k = 0; k < out.size(); ++k) apply_expected_failure(runs[k], out[k]);
  return out;
}

}  // namespace

std::vector<CaseOutcome> settle_campaign(const std::vector<TestCase>& cases,
                                         const ExpandedCampaign& expanded,
                                         std::vector<CaseOutcome> run_outcomes,
                                         const CampaignOptions& options) {
  apply_comparisons(expanded.runs, run_outcomes);
  std::vector<CaseOutcome> folded = fold_campaign(cases, expanded, std::move(run_outcomes));
  settle_outcomes(cases, options, folded);
  return folded;
}

std::vector<CaseOutcome> run_campaign(const std::vector<TestCase>& all_cases,
                                      const CampaignOptions& options) {
  // Monte Carlo cases run as their draws, each like a case; their outcomes fold back at the end.
  const ExpandedCampaign expanded = expand_draws(all_cases, options.max_draws);
  if (options.shard) return run_shard(all_cases, expanded, options);
  CampaignRuns runs(expanded.runs, options, comparison_windows(expanded.runs));
  run_all(expanded.runs, options, runs);
  return settle_campaign(all_cases, expanded, std::move(runs.outcomes()), options);
}

}  // namespace zenith::bench
