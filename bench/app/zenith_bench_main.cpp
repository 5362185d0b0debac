// zenith-bench: validates controller releases against the test-case catalogue (issue 6).
//
//   zenith-bench run [CASE_OR_DIR ...] [--controller PATH] [--plant PATH] [--out DIR] [--jobs N]
//                                           virtual-time cases (real time: issue 7)
//   zenith-bench validate CASE_OR_DIR ...   every case read and checked, the plant's and the
//                                           controller's sections by their own parsers
//   zenith-bench list CASE_OR_DIR ...       one line per case
//
// Exit status: 0 when every case passed (or is valid), 1 when a case failed, 2 for invalid
// input or set-up errors (each error printed with file, line and field).
#include <fmt/format.h>

#include <fmt/chrono.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "bench/app/process_configs.hpp"
#include "bench/cases/case_loader.hpp"
#include "bench/run/case_run.hpp"
#include "bench/run/junit_xml.hpp"
#include "bench/run/summary_json.hpp"

namespace {

using namespace zenith;

const char* time_name(bench::TimeMode m) {
  return m == bench::TimeMode::kVirtual ? "virtual" : "realtime";
}

std::string join(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& i : items) s += (s.empty() ? "" : ",") + i;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"zenith-bench: test cases for the antenna control unit"};
  app.require_subcommand(1);
  std::vector<std::string> paths;
  auto* validate = app.add_subcommand("validate", "read and check test cases");
  validate->add_option("CASE_OR_DIR", paths, "case files or folders of them")->required();
  auto* list = app.add_subcommand("list", "list test cases");
  list->add_option("CASE_OR_DIR", paths, "case files or folders of them")->required();
  auto* run = app.add_subcommand("run", "run test cases (default: the catalogue)");
  run->add_option("CASE_OR_DIR", paths, "case files or folders of them");
  bench::RunOptions options;
  options.controller_path = ZENITH_ACU_PATH;
  options.plant_path = ZENITH_PLANT_PATH;
  options.canbus_path = ZENITH_CANBUS_PATH;
  std::string out_dir;
  run->add_option("--controller", options.controller_path, "the controller binary under test")
      ->check(CLI::ExistingFile);
  run->add_option("--plant", options.plant_path, "the plant emulator")->check(CLI::ExistingFile);
  run->add_option("--out", out_dir, "results folder (default: a new one under out/)");
  int jobs = 1;
  run->add_option("--jobs", jobs, "cases run in parallel (each with its own bus and DDS domain)")
      ->check(CLI::Range(1, 64));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "zenith-bench: %s\n", e.what());
    return 2;
  }

  if (run->parsed() && paths.empty()) paths.push_back(ZENITH_CATALOGUE_DIR);
  std::vector<std::filesystem::path> files;
  try {
    files = bench::find_cases(paths);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "zenith-bench: %s\n", e.what());
    return 2;
  }
  if (files.empty()) {
    std::fprintf(stderr, "zenith-bench: no case files (*.yaml) in %s\n", join(paths).c_str());
    return 2;
  }
  int invalid = 0;
  std::vector<bench::TestCase> cases;
  for (const auto& f : files) {
    try {
      const bench::TestCase c = bench::load_case(f);
      bench::check_process_configs(c);
      cases.push_back(c);
      if (list->parsed()) {
        std::printf("%-32s %-8s %6.1f s  %-10s %-28s %s\n", c.name.c_str(), time_name(c.time),
                    c.duration_s, std::string(bench::trajectory_kind(c.trajectory)).c_str(),
                    join(c.tags).c_str(), c.description.c_str());
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "zenith-bench: %s\n", e.what());
      ++invalid;
    }
  }
  if (validate->parsed()) {
    std::printf("zenith-bench: %zu case(s), %zu valid, %d invalid\n", files.size(),
                files.size() - static_cast<std::size_t>(invalid), invalid);
  }
  if (!run->parsed()) return invalid == 0 ? 0 : 2;
  if (invalid > 0) return 2;

  // Every case has its own folder, bus and DDS domain.
  if (out_dir.empty()) {
    const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    out_dir = fmt::format("out/run-{:%Y%m%d-%H%M%S}", fmt::localtime(now));
  }
  std::vector<bench::CaseOutcome> outcomes(cases.size());
  std::mutex console;
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t i = next++; i < cases.size(); i = next++) {
      const bench::TestCase& c = cases[i];
      bench::RunOptions o = options;
      o.out_dir = std::filesystem::path(out_dir) / c.name;
      {
        const std::lock_guard<std::mutex> lock(console);
        std::fprintf(stderr, "zenith-bench: [%zu/%zu] %s (%.0f s %s) ...\n", i + 1, cases.size(),
                     c.name.c_str(), c.duration_s, time_name(c.time));
      }
      outcomes[i] = bench::run_case(c, o);
      const auto& r = outcomes[i];
      const std::lock_guard<std::mutex> lock(console);
      std::fprintf(stderr, "zenith-bench: [%zu/%zu] %s: %s in %.1f s%s%s\n", i + 1, cases.size(),
                   c.name.c_str(), bench::to_string(r.verdict), r.wall_s,
                   r.error.empty() ? "" : ": ", r.error.c_str());
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < std::min<int>(jobs, static_cast<int>(cases.size())); ++j) {
    pool.emplace_back(worker);
  }
  for (auto& t : pool) t.join();
  int failed = 0, errors = 0;
  for (const auto& r : outcomes) {
    failed += r.verdict == bench::Verdict::kFail ? 1 : 0;
    errors += r.verdict == bench::Verdict::kError ? 1 : 0;
  }
  std::filesystem::create_directories(out_dir);
  bench::write_summary_json(std::filesystem::path(out_dir) / "summary.json", outcomes);
  bench::write_junit_xml(std::filesystem::path(out_dir) / "junit.xml", outcomes);
  std::printf("%-28s %-7s %12s %12s %12s  %s\n", "case", "verdict", "rms_deg", "max_deg",
              "fault_ms", "failed criteria");
  for (const auto& r : outcomes) {
    std::string failing;
    for (const auto& cr : r.criteria) {
      if (!cr.passed)
        failing += fmt::format("{}{}={:.4g} ({} {})", failing.empty() ? "" : ", ", cr.metric,
                               cr.value, cr.bound, cr.limit);
    }
    const auto get = [&](const char* k) {
      const auto it = r.metrics.find(k);
      return it == r.metrics.end() ? std::nan("") : it->second;
    };
    std::printf("%-28s %-7s %12.5f %12.5f %12.1f  %s\n", r.name.c_str(),
                bench::to_string(r.verdict), get("pointing_error_rms_deg"),
                get("pointing_error_max_deg"), get("fault_detect_ms"), failing.c_str());
  }
  std::printf("zenith-bench: %zu case(s): %zu passed, %d failed, %d errors; %s/summary.json\n",
              outcomes.size(), outcomes.size() - static_cast<std::size_t>(failed + errors), failed,
              errors, out_dir.c_str());
  return errors > 0 ? 2 : (failed > 0 ? 1 : 0);
}
