// zenith-bench: validates controller releases against the test-case catalogue (issue 6).
// Today: `validate` and `list`; `run` arrives with the runner.
//
//   zenith-bench validate CASE_OR_DIR ...   every case read and checked, the plant's and the
//                                           controller's sections by their own parsers
//   zenith-bench list CASE_OR_DIR ...       one line per case
//
// Exit status: 0 when every case is valid, 2 for invalid input (each error printed with file,
// line and field).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>
#include <vector>

#include "bench/app/process_configs.hpp"
#include "bench/cases/case_loader.hpp"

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
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "zenith-bench: %s\n", e.what());
    return 2;
  }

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
  for (const auto& f : files) {
    try {
      const bench::TestCase c = bench::load_case(f);
      bench::check_process_configs(c);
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
  return invalid == 0 ? 0 : 2;
}
