#include "bench/app/campaign.hpp"

#include <fmt/chrono.h>
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <thread>

#include "bench/app/process_configs.hpp"
#include "bench/cases/case_loader.hpp"
#include "bench/run/atomic_file.hpp"
#include "bench/run/bus_choice.hpp"
#include "bench/run/comparisons.hpp"
#include "bench/run/interrupt.hpp"
#include "bench/run/junit_xml.hpp"
#include "bench/run/monte_carlo.hpp"
#include "bench/run/summary_json.hpp"
#include "tools/config/yaml_reader.hpp"

namespace zenith::bench {
namespace {

const char* time_name(TimeMode m) { return m == TimeMode::kVirtual ? "virtual" : "realtime"; }

}  // namespace

void add_compared_cases(std::vector<TestCase>& cases, const std::string& controller_path) {
  for (;;) {
    const std::vector<std::string> missing = missing_references(cases);
    if (missing.empty()) return;
    for (const std::string& name : missing) {
      const TestCase* referrer = nullptr;
      for (const TestCase& c : cases) {
        for (const Comparison& cmp : c.comparisons) {
          if (cmp.against == name && referrer == nullptr) referrer = &c;
        }
      }
      bool found = false;
      for (const auto& file : find_cases({referrer->source.parent_path().string()})) {
        TestCase other = load_case(file);
        if (other.name != name) continue;
        check_process_configs(other, controller_path);
        fmt::print(stderr, "zenith-bench: {} compares against {}: running {} too\n", referrer->name,
                   name, file.string());
        cases.push_back(std::move(other));
        found = true;
        break;
      }
      if (!found) {
        int line = 0;
        for (const Comparison& cmp : referrer->comparisons) {
          if (cmp.against == name) line = cmp.line;
        }
        throw config::ConfigError(fmt::format("{}:{}: criteria.against: no case named {} in {}",
                                              referrer->source.string(), line, name,
                                              referrer->source.parent_path().string()));
      }
    }
  }
}

namespace {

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
}  // namespace

std::string stalled_floor(const CaseOutcome& r) {
  if (!r.os_floor || !(r.os_floor->max_us > kCleanFloorMaxUs)) return {};
  return fmt::format("cyclictest max {:.1f} ms on the controller's CPUs, beyond TIM-1's 1 ms",
                     r.os_floor->max_us * 1e-3);
}

std::vector<CaseOutcome> run_campaign(const std::vector<TestCase>& all_cases,
                                      const CampaignOptions& options) {
  // Monte Carlo cases run as their draws, each like a case; their outcomes fold back at the end.
  const ExpandedCampaign expanded = expand_draws(all_cases, options.max_draws);
  const std::vector<TestCase>& cases = expanded.runs;
  std::vector<CaseOutcome> outcomes(cases.size());
  const auto windows = comparison_windows(cases);
  std::mutex console;
  create_out_dir(options.out_dir);
  // On disk as each case finishes: its result.json, and a summary.json of the finished ones
  // that says the campaign is not complete (what a killed bench leaves).
  std::vector<bool> finished(cases.size(), false);
  const auto record = [&](std::size_t i) {
    const std::lock_guard<std::mutex> lock(console);
    finished[i] = true;
    try {
      create_out_dir(options.out_dir / cases[i].name);
      write_case_result_json(options.out_dir / cases[i].name / "result.json",
                             as_expected(cases[i], outcomes[i]));
    } catch (const WriteError& e) {
      outcomes[i].verdict = Verdict::kError;
      outcomes[i].error = e.what();
    }
    std::vector<CaseOutcome> done;
    CampaignProgress progress;
    progress.complete = false;
    progress.interrupted = interrupted();
    for (std::size_t k = 0; k < cases.size(); ++k) {
      if (finished[k]) {
        done.push_back(as_expected(cases[k], outcomes[k]));
      } else {
        progress.not_run.push_back(cases[k].name);
      }
    }
    try {
      write_summary_json(options.out_dir / "summary.json", done, options.requirements, progress);
    } catch (const WriteError& e) {
      fmt::print(stderr, "zenith-bench: {}\n", e.what());
    }
  };
  const auto run_one = [&](std::size_t i) {
    const TestCase& c = cases[i];
    if (interrupted()) {  // not started: the campaign was cut short before it
      CaseOutcome& r = outcomes[i];
      r.name = c.name;
      r.verdict = Verdict::kInterrupted;
      r.error = "not run: the campaign was interrupted";
      return;
    }
    RunOptions o = options.run;
    o.out_dir = options.out_dir / c.name;
    o.extra_windows = windows[i];
    const TimeMode time = o.time.value_or(c.time);
    if (time == TimeMode::kVirtual) {
      if (const std::string why = needs_real_time(c); !why.empty()) {
        CaseOutcome& r = outcomes[i];
        r.name = c.name;
        r.verdict = Verdict::kSkipped;
        r.time = time_name(time);
        r.skip_reason = fmt::format("needs real time: {}", why);
        r.started_utc = r.ended_utc = utc_now();
        const std::lock_guard<std::mutex> lock(console);
        fmt::print(stderr, "zenith-bench: [{}/{}] {}: skipped, {}\n", i + 1, cases.size(), c.name,
                   r.skip_reason);
        return;
      }
    }
    std::string bus_reason;
    try {
      const BusChoice choice = choose_bus(options.bus, time);
      o.bus = choice.bus;
      bus_reason = choice.reason;
    } catch (const std::exception& e) {
      outcomes[i].name = c.name;
      outcomes[i].error = e.what();
      outcomes[i].started_utc = outcomes[i].ended_utc = utc_now();
      return;
    }
    {
      const std::lock_guard<std::mutex> lock(console);
      fmt::print(stderr, "zenith-bench: [{}/{}] {} ({:.0f} s {}, bus {}: {}) ...\n", i + 1,
                 cases.size(), c.name, c.duration_s, time_name(time), o.bus, bus_reason);
    }
    const std::string started = utc_now();
    std::vector<std::string> discarded;
    for (int attempt = 1;; ++attempt) {
      outcomes[i] = run_case(c, o);
      const std::string stall = stalled_floor(outcomes[i]);
      if (time != TimeMode::kRealtime || outcomes[i].verdict != Verdict::kFail || stall.empty() ||
          attempt >= options.realtime_attempts) {
        if (!stall.empty() && outcomes[i].verdict == Verdict::kFail) {
          outcomes[i].notes.push_back(
              fmt::format("the OS floor stalled in this run too ({}): its failure may be the "
                          "machine's",
                          stall));
        }
        outcomes[i].attempts = attempt;
        break;
      }
      std::string failing;
      for (const auto& cr : outcomes[i].criteria) {
        if (!cr.passed) failing += (failing.empty() ? "" : ", ") + cr.metric;
      }
      discarded.push_back(
          fmt::format("run {} did not count: it failed ({}) while {}", attempt, failing, stall));
      const std::lock_guard<std::mutex> lock(console);
      fmt::print(stderr, "zenith-bench: [{}/{}] {}: {}; running it again\n", i + 1, cases.size(),
                 c.name, discarded.back());
    }
    outcomes[i].notes.insert(outcomes[i].notes.begin(), discarded.begin(), discarded.end());
    outcomes[i].started_utc = started;
    outcomes[i].ended_utc = utc_now();
    const auto& r = outcomes[i];
    const std::lock_guard<std::mutex> lock(console);
    const std::string speed =
        r.run_wall_s > 0
            ? fmt::format(" ({:.0f} s of case time at {:.0f}x after {:.1f} s of start-up)",
                          c.duration_s, c.duration_s / r.run_wall_s, r.start_wall_s)
            : "";
    fmt::print(stderr, "zenith-bench: [{}/{}] {}: {} in {:.1f} s{}{}{}\n", i + 1, cases.size(),
               c.name, to_string(as_expected(c, r).verdict), r.wall_s, speed,
               r.error.empty() ? "" : ": ", r.error);
  };
  const auto run_and_record = [&](std::size_t i) {
    run_one(i);
    record(i);
  };
  // Virtual-time cases share the machine, --jobs at a time; real-time cases then run one at a
  // time with nothing else of the bench beside them (their timing is theirs alone).
  std::vector<std::size_t> virtual_cases, realtime_cases;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const bool realtime = options.run.time.value_or(cases[i].time) == TimeMode::kRealtime;
    (realtime ? realtime_cases : virtual_cases).push_back(i);
  }
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t k = next++; k < virtual_cases.size(); k = next++) {
      run_and_record(virtual_cases[k]);
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < std::min<int>(options.jobs, static_cast<int>(virtual_cases.size())); ++j) {
    pool.emplace_back(worker);
  }
  for (auto& t : pool) t.join();
  for (const std::size_t i : realtime_cases) run_and_record(i);  // an interrupted one says so
  apply_comparisons(cases, outcomes);
  std::vector<CaseOutcome> folded = fold_campaign(all_cases, expanded, std::move(outcomes));
  for (std::size_t i = 0; i < all_cases.size(); ++i) {
    apply_expected_failure(all_cases[i], folded[i]);
    // The comparisons may have changed a case's verdict since its result.json was written.
    const auto dir = options.out_dir / folded[i].name;
    if (folded[i].monte_carlo_draws > 0 || !std::filesystem::is_directory(dir)) continue;
    try {
      write_case_result_json(dir / "result.json", folded[i]);
    } catch (const WriteError& e) {
      folded[i].verdict = Verdict::kError;
      folded[i].error = e.what();
    }
  }
  return folded;
}

void print_table(const std::vector<CaseOutcome>& outcomes) {
  std::fflush(stderr);
  // Pointing on the sky against the bench's target, over each case's first pointing window.
  std::printf("%-28s %-7s %-8s %11s %11s %10s %10s %9s  %s\n", "case", "verdict", "time", "rms_deg",
              "max_deg", "jitter_us", "os_p99_us", "fault_ms", "failed criteria");
  for (const auto& r : outcomes) {
    std::string failing = r.skip_reason;
    if (r.verdict == Verdict::kXfail) failing = fmt::format("expected: {}; ", r.xfail);
    if (r.verdict == Verdict::kXpass)
      failing = "PASSES ALTHOUGH EXPECTED TO FAIL: remove its xfail";
    if (r.monte_carlo_draws > 0) {
      int failed = 0;
      for (const auto& d : r.draws) failed += d.verdict == Verdict::kFail ? 1 : 0;
      failing += fmt::format("{}{} draws, {} failed their own criteria",
                             failing.empty() ? "" : "; ", r.draws.size(), failed);
    }
    for (const auto& cr : r.criteria) {
      if (cr.passed) continue;
      std::string what =
          cr.against.empty() ? cr.metric : fmt::format("{} vs {}", cr.metric, cr.against);
      if (!cr.over_draws.empty()) what += " " + cr.over_draws;
      failing += fmt::format("{}{}={:.4g} ({} {})", failing.empty() ? "" : ", ", what, cr.value,
                             cr.bound, cr.limit);
    }
    const auto get = [&](const char* k) {
      const auto it = r.metrics.find(k);
      return it == r.metrics.end() ? std::nan("") : it->second;
    };
    std::printf("%-28s %-7s %-8s %11.5f %11.5f %10.1f %10.1f %9.1f  %s\n", r.name.c_str(),
                to_string(r.verdict), r.time.c_str(), r.pointing_rms_deg, r.pointing_max_deg,
                get("sync_jitter_p99_us"), get("os_latency_p99_us"), get("fault_detect_ms"),
                failing.c_str());
  }
  std::fflush(stdout);
}

int finish_campaign(const std::vector<CaseOutcome>& outcomes, const CampaignOptions& options,
                    void (*report)(const std::string& results_dir)) {
  int failed = 0, errors = 0, skipped = 0, xfailed = 0, xpassed = 0, cut = 0;
  CampaignProgress progress;
  progress.interrupted = interrupted();
  for (const auto& r : outcomes) {
    failed += r.verdict == Verdict::kFail ? 1 : 0;
    errors += r.verdict == Verdict::kError ? 1 : 0;
    skipped += r.verdict == Verdict::kSkipped ? 1 : 0;
    xfailed += r.verdict == Verdict::kXfail ? 1 : 0;
    xpassed += r.verdict == Verdict::kXpass ? 1 : 0;
    if (r.verdict == Verdict::kInterrupted) {
      ++cut;
      progress.not_run.push_back(r.name);
    }
  }
  progress.complete = cut == 0;
  try {
    write_summary_json(options.out_dir / "summary.json", outcomes, options.requirements, progress);
    write_junit_xml(options.out_dir / "junit.xml", outcomes);
  } catch (const WriteError& e) {
    print_table(outcomes);
    fmt::print(stderr, "zenith-bench: {}: the campaign's results are not on disk\n", e.what());
    return 2;
  }
  print_table(outcomes);
  if (report != nullptr && !interrupted()) report(options.out_dir.string());
  std::string others;
  if (skipped > 0) others += fmt::format(", {} skipped", skipped);
  if (xfailed > 0) others += fmt::format(", {} failed as expected (xfail)", xfailed);
  if (xpassed > 0) others += fmt::format(", {} XPASS", xpassed);
  if (cut > 0) others += fmt::format(", {} interrupted or not run", cut);
  fmt::print("zenith-bench: {} case(s): {} passed, {} failed, {} errors{}; {}/summary.json\n",
             outcomes.size(),
             outcomes.size() -
                 static_cast<std::size_t>(failed + errors + skipped + xfailed + xpassed + cut),
             failed, errors, others, options.out_dir.string());
  for (const auto& r : outcomes) {
    if (r.verdict == Verdict::kXpass) {
      fmt::print(
          "zenith-bench: XPASS: {} passes although expected to fail ({}): remove its xfail\n",
          r.name, r.xfail);
    }
  }
  std::fflush(stdout);
  if (interrupted() || cut > 0) {
    fmt::print(stderr, "zenith-bench: interrupted: the summary says which cases did not run\n");
    return 2;
  }
  return errors > 0 ? 2 : (failed > 0 ? 1 : 0);
}

}  // namespace zenith::bench
