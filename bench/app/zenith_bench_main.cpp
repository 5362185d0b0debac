// zenith-bench: validates controller releases against the test-case catalogue.
//
//   zenith-bench run [CASE_OR_DIR ...] [--controller PATH] [--plant PATH]
//                    [--bus auto|sim|socketcan:IFACE] [--time virtual|realtime] [--out DIR]
//                    [--jobs N] [--seed N] [--draws N] [--no-report]
//                                           the catalogue (test_cases/) without a case
//   zenith-bench validate CASE_OR_DIR ...   every case read and checked, the plant's and the
//                                           controller's sections by their own parsers
//   zenith-bench list CASE_OR_DIR ...       one line per case
//   zenith-bench replay LOG [--controller PATH] [--case CASE] [--tolerance SIGNAL=VALUE ...]
//                                           a recorded log into a controller, compared
//   zenith-bench import LOG --out CASE.yaml [--force]
//                                           a recorded log becomes a test case
//
// Exit status: 0 when every case passed (or is valid), 1 when a case failed, 2 for invalid
// input or set-up errors (each error printed with file, line and field).
#include <fmt/format.h>

#include <fmt/chrono.h>
#include <signal.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "bench/app/campaign.hpp"
#include "bench/app/import_command.hpp"
#include "bench/app/process_configs.hpp"
#include "bench/app/replay_command.hpp"
#include "bench/app/report_tool.hpp"
#include "bench/cases/case_loader.hpp"
#include "bench/cases/requirement_set.hpp"
#include "bench/run/case_run.hpp"
#include "bench/run/interrupt.hpp"
#include "bench/run/junit_xml.hpp"
#include "bench/run/summary_json.hpp"
#include "tools/process/heap_retention.hpp"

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

// The first SIGINT/SIGTERM stops the campaign cleanly (summary written, processes ended); a
// second one ends the bench at once (the children get SIGTERM from their parent-death signal).
void on_signal(int) {
  if (bench::interrupted()) _exit(130);
  bench::request_interrupt();
}

}  // namespace

int main(int argc, char** argv) {
  zenith::process::retain_freed_heap();  // no page faults from a trimmed heap (its header)
  CLI::App app{"zenith-bench: test cases for the antenna control unit"};
  app.require_subcommand(1);
  std::vector<std::string> paths;
  auto* validate = app.add_subcommand("validate", "read and check test cases");
  validate->add_option("CASE_OR_DIR", paths, "case files or folders of them")->required();
  auto* list = app.add_subcommand("list", "list test cases");
  list->add_option("CASE_OR_DIR", paths, "case files or folders of them")->required();
  // The controller checks its own section of each case (--check-config).
  std::string check_controller = ZENITH_ACU_PATH;
  validate
      ->add_option("--controller", check_controller,
                   "the controller that checks the cases' controller.config (default: the "
                   "zenith-acu built here)")
      ->check(CLI::ExistingFile);
  // Each criterion's `req` is checked against the requirements (docs/requirements.md).
  std::string requirements_path = ZENITH_REQUIREMENTS_FILE;
  bool every_traced = false;
  validate->add_flag("--every-criterion-traced", every_traced,
                     "a criterion without `req` is an error too (the catalogue's rule)");
  auto* run = app.add_subcommand("run", "run test cases (default: the catalogue)");
  for (auto* sub : {validate, run}) {
    sub->add_option("--requirements", requirements_path,
                    "the requirements the criteria's `req` name (default: docs/requirements.md "
                    "of the source tree)")
        ->check(CLI::ExistingFile);
  }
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
  bench::CampaignOptions campaign;
  run->add_option("--jobs", campaign.jobs,
                  "cases run in parallel (each with its own bus and DDS domain)")
      ->check(CLI::Range(1, 64));
  run->add_option("--bus", campaign.bus,
                  "auto (vcan0 where the kernel has CAN, else the built-in bus), sim, or "
                  "socketcan:IFACE")
      ->default_val("auto");
  std::string time_option;
  run->add_option("--time", time_option, "run every case in this time mode (default: the case's)")
      ->check(CLI::IsMember({"virtual", "realtime"}));
  std::int64_t seed = -1;
  run->add_option("--seed", seed, "the plant's seed for every case (default: each case's)")
      ->check(CLI::Range(std::int64_t{0}, INT64_MAX));
  int max_draws = 0;
  run->add_option("--draws", max_draws,
                  "at most N draws of each Monte Carlo case (a smoke run; default: all)")
      ->check(CLI::Range(1, bench::kMaxMonteCarloDraws));
  bool no_report = false;
  run->add_flag("--no-report", no_report, "no HTML report (tools/report)");
  run->add_option("--attempts", campaign.realtime_attempts,
                  "real time: runs of a case at most, when a failed run's OS floor stalled "
                  "beyond 1 ms (default 3; 1: never again)")
      ->check(CLI::Range(1, 10));
  auto* replay = app.add_subcommand("replay", "replay a recorded CAN log into a controller");
  bench::ReplayCommandOptions replay_options;
  replay_options.controller_path = ZENITH_ACU_PATH;
  replay_options.canbus_path = ZENITH_CANBUS_PATH;
  replay->add_option("LOG", replay_options.log, "candump -L log (can-utils, Zenith, python-can)")
      ->required();
  replay->add_option("--controller", replay_options.controller_path, "the controller binary")
      ->check(CLI::ExistingFile);
  replay->add_option("--out", replay_options.out_dir, "results folder (default: under out/)");
  replay->add_option("--case", replay_options.case_file,
                     "the case whose commands the controller gets (default: the one that made "
                     "the log, named in case_file beside it)");
  replay->add_option("--config", replay_options.controller_config, "the controller's config");
  replay->add_option("--mode", replay_options.mode, "the controller's initial mode")
      ->check(CLI::IsMember({"joint", "workspace"}));
  std::string sdo_mode = "timed";
  replay
      ->add_option("--sdo", sdo_mode,
                   "SDO responses at their recorded times (timed), or as answers to the "
                   "controller's requests (answer: a field log whose timing differs)")
      ->check(CLI::IsMember({"timed", "answer"}));
  replay->add_option("--interface", replay_options.interface,
                     "replay only the frames of this interface of the log (after --map-interface)");
  replay->add_option("--map-interface", replay_options.interface_maps,
                     "rename the log's interfaces: OLD=NEW or *=NEW");
  replay->add_flag("--no-report", replay_options.no_report, "no HTML report (tools/report)");
  replay->add_option("--tolerance", replay_options.tolerances,
                     "per signal, e.g. target_pu=5, sync_ns=100000, controlword_mask=0x027F");
  auto* import = app.add_subcommand("import", "turn a recorded CAN log into a test case");
  bench::ImportOptions import_options;
  import->add_option("LOG", import_options.log, "candump -L log")->required();
  import
      ->add_option("--out", import_options.out_case,
                   "the case file to write (its ephemeris beside it)")
      ->required();
  import->add_option("--interface", import_options.interface, "only the frames of this interface");
  import->add_flag("--force", import_options.force,
                   "replace an existing case file and its ephemeris (default: refuse)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "zenith-bench: %s\n", e.what());
    return 2;
  }

  if (import->parsed()) return bench::import_command(import_options);
  if (replay->parsed()) {
    replay_options.answer_sdo = sdo_mode == "answer";
    return bench::replay_command(replay_options);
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
  bench::RequirementSet requirements;
  try {
    requirements = bench::load_requirements(requirements_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "zenith-bench: %s\n", e.what());
    return 2;
  }
  int invalid = 0;
  std::vector<bench::TestCase> cases;
  for (const auto& f : files) {
    try {
      const bench::TestCase c = bench::load_case(f);
      const std::vector<std::string> untraced =
          bench::check_requirements(c, requirements, every_traced);
      if (!untraced.empty()) {
        for (std::size_t i = 0; i + 1 < untraced.size(); ++i)
          std::fprintf(stderr, "zenith-bench: %s\n", untraced[i].c_str());
        throw std::runtime_error(untraced.back());
      }
      bench::check_process_configs(c, run->parsed() ? options.controller_path : check_controller);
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

  if (max_draws > 0) campaign.max_draws = max_draws;
  if (seed >= 0) {
    for (auto& c : cases) {
      if (c.monte_carlo) {  // its draws' seeds start there
        c.monte_carlo->seed = std::min<std::int64_t>(seed, INT64_MAX - bench::kMaxMonteCarloDraws);
        continue;
      }
      // reset, not assignment: an assigned yaml-cpp Node writes through to the nodes sharing it.
      c.plant.node.reset(c.plant.node.IsMap() ? YAML::Clone(c.plant.node)
                                              : YAML::Node(YAML::NodeType::Map));
      c.plant.node["seed"] = seed;
      c.plant_seed = seed;
    }
  }
  if (!time_option.empty()) {
    campaign.run.time =
        time_option == "virtual" ? bench::TimeMode::kVirtual : bench::TimeMode::kRealtime;
  }
  try {
    bench::add_compared_cases(cases, options.controller_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "zenith-bench: %s\n", e.what());
    return 2;
  }

  // Every case has its own folder, bus and DDS domain.
  if (out_dir.empty()) {
    const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    out_dir = fmt::format("out/run-{:%Y%m%d-%H%M%S}", fmt::localtime(now));
  }
  campaign.out_dir = out_dir;
  campaign.run.controller_path = options.controller_path;
  campaign.run.plant_path = options.plant_path;
  campaign.run.canbus_path = options.canbus_path;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  campaign.requirements = &requirements;
  std::vector<bench::CaseOutcome> outcomes;
  try {
    outcomes = bench::run_campaign(cases, campaign);
  } catch (const std::exception& e) {  // Monte Carlo cases that cannot be paired; --out a file
    std::fprintf(stderr, "zenith-bench: %s\n", e.what());
    return 2;
  }
  return bench::finish_campaign(outcomes, campaign, no_report ? nullptr : &bench::make_report);
}
