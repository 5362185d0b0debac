// zenith-bench as a process: no child outlives it, whether it is interrupted (Ctrl-C: the
// summary is still written, exit 2) or killed (the children's parent-death signal); a child
// that cannot start is the case's error, not the bench's crash.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/app/test/bench_command.hpp"
#include "bench/cases/test/case_files.hpp"

extern char** environ;

namespace {

using namespace std::chrono_literals;
using zenith::bench::test::children_of;
using zenith::bench::test::file_text;
using zenith::bench::test::run_command;
using zenith::bench::test::test_dir;
using zenith::bench::test::write_file;

// A case that runs long enough to be caught running.
constexpr const char* kLongCase = R"(name: long-hold
description: "Holds for ten virtual minutes"
duration_s: 600
trajectory: {kind: hold, az_deg: 0, el_deg: 70}
plant: {profile: ideal}
)";

// Outside the CPU slots: the tests below wait a bounded time for the bench's children, and other
// tests of the suite may hold the slots for minutes.
pid_t spawn_bench(const std::filesystem::path& dir, std::vector<std::string> extra = {}) {
  std::vector<std::string> args{ZENITH_BENCH_PATH,
                                "run",
                                (dir / "long.yaml").string(),
                                "--out",
                                (dir / "out").string(),
                                "--no-report",
                                "--no-cpu-slots"};
  args.insert(args.end(), extra.begin(), extra.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ), 0);
  return pid;
}

bool alive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const auto close = line.rfind(')');
  return close != std::string::npos && line[close + 2] != 'Z';
}

// The bench with its bus daemon, plant and controller running.
std::vector<pid_t> wait_for_children(pid_t bench) {
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (std::chrono::steady_clock::now() < deadline) {
    const auto kids = children_of(bench);
    if (kids.size() >= 3) return kids;
    std::this_thread::sleep_for(50ms);
  }
  return children_of(bench);
}

bool all_gone(const std::vector<pid_t>& pids, std::chrono::seconds within) {
  const auto deadline = std::chrono::steady_clock::now() + within;
  while (std::chrono::steady_clock::now() < deadline) {
    bool any = false;
    for (const pid_t p : pids) any = any || alive(p);
    if (!any) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

TEST(BenchProcess, InterruptedItStopsItsChildrenAndStillWritesTheSummary) {
  const auto dir = test_dir();
  write_file(dir / "long.yaml", kLongCase);
  const pid_t bench = spawn_bench(dir);
  const auto kids = wait_for_children(bench);
  ASSERT_GE(kids.size(), 3u) << "bus daemon, plant and controller";
  std::this_thread::sleep_for(500ms);  // commanding has begun
  kill(bench, SIGINT);
  int status = 0;
  ASSERT_EQ(waitpid(bench, &status, 0), bench);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_TRUE(all_gone(kids, 20s));
  std::ifstream summary(dir / "out" / "summary.json");
  std::stringstream text;
  text << summary.rdbuf();
  EXPECT_NE(text.str().find("\"verdict\": \"interrupted\""), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("\"complete\": false, \"interrupted\": true"), std::string::npos)
      << text.str();
}

// Killed as its children start (they may still wait for its readers) and mid-case (their
// streams' readers gone without a goodbye): the parent-death signal must end them either way.
TEST(BenchProcess, KilledItLeavesNoChildBehind) {
  for (const auto after : {0ms, 500ms}) {
    const auto dir = test_dir();
    write_file(dir / "long.yaml", kLongCase);
    const pid_t bench = spawn_bench(dir);
    const auto kids = wait_for_children(bench);
    ASSERT_GE(kids.size(), 3u);
    std::this_thread::sleep_for(after);
    kill(bench, SIGKILL);
    int status = 0;
    ASSERT_EQ(waitpid(bench, &status, 0), bench);
    EXPECT_TRUE(all_gone(kids, 20s)) << "killed " << after.count() << " ms after its children";
  }
}

TEST(BenchProcess, APlantThatCannotStartIsTheCasesErrorInBothTimeModes) {
  // The session's threads (the recorder in real time, the DDS taker in virtual time) are
  // running when the plant's exit is noticed: they must stop cleanly, not std::terminate.
  for (const std::string time : {"virtual", "realtime"}) {
    const auto dir = test_dir();
    write_file(dir / "long.yaml", kLongCase);
    const pid_t bench = spawn_bench(dir, {"--plant", "/bin/false", "--time", time});
    int status = 0;
    ASSERT_EQ(waitpid(bench, &status, 0), bench);
    ASSERT_TRUE(WIFEXITED(status)) << time << ": ended by signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 2) << time;
    std::ifstream summary(dir / "out" / "summary.json");
    std::stringstream text;
    text << summary.rdbuf();
    EXPECT_NE(text.str().find("zenith-plant ended at start (exit status 1"), std::string::npos)
        << time << ": " << text.str();
  }
}

// The controller's refusal is its verdict on the case's command: the case fails on
// commands_refused (judged max 0 unless the case bounds it itself), and the reason is noted.
TEST(BenchProcess, ACommandTheControllerRefusesFailsTheCase) {
  const auto dir = test_dir();
  write_file(dir / "long.yaml", R"(name: below-reach
description: "Points below the mount's elevation reach"
duration_s: 3
trajectory: {kind: hold, az_deg: 10, el_deg: 2}
plant: {profile: ideal}
)");
  const pid_t bench = spawn_bench(dir);
  int status = 0;
  ASSERT_EQ(waitpid(bench, &status, 0), bench);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1) << "a failed case, not an error";
  std::ifstream summary(dir / "out" / "summary.json");
  std::stringstream text;
  text << summary.rdbuf();
  EXPECT_NE(text.str().find("\"commands_refused\""), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("the controller refused the command of 1.000 s"), std::string::npos)
      << text.str();
  EXPECT_NE(text.str().find("\"verdict\": \"fail\""), std::string::npos) << text.str();
}

// A case expected to fail (xfail) that fails is no failure of the campaign, and one that passes
// says so loudly; criteria carry their requirement into summary.json, with the requirements.
TEST(BenchProcess, ExpectedFailuresAndRequirementsReachTheResults) {
  const auto dir = test_dir();
  write_file(dir / "cases" / "a-refused.yaml", R"yaml(name: a-refused
description: "Points below the mount's elevation reach"
xfail: "the controller refuses el 2 deg (below its reach)"
duration_s: 3
trajectory: {kind: hold, az_deg: 10, el_deg: 2}
plant: {profile: ideal}
)yaml");
  write_file(dir / "cases" / "b-holds.yaml", R"(name: b-holds
description: "Holds"
xfail: "expected to lose telemetry"
duration_s: 3
trajectory: {kind: hold, az_deg: 0, el_deg: 70}
plant: {profile: ideal}
criteria:
  - {metric: telemetry_lost, max: 0, req: TEL-1}
)");
  const std::string out = (dir / "out").string();
  const std::string command = std::string(ZENITH_BENCH_PATH) + " run " + (dir / "cases").string() +
                              " --no-report --out " + out + " 2>&1";
  std::string console;
  const int status = run_command(command, console);
  ASSERT_TRUE(WIFEXITED(status)) << console;
  EXPECT_EQ(WEXITSTATUS(status), 0) << console;
  EXPECT_NE(console.find("1 failed as expected (xfail), 1 XPASS"), std::string::npos) << console;
  EXPECT_NE(console.find("XPASS: b-holds passes although expected to fail"), std::string::npos)
      << console;
  // Each case's own line and result.json say so too, as the case finishes.
  EXPECT_NE(console.find("a-refused: xfail in"), std::string::npos) << console;
  EXPECT_NE(console.find("b-holds: xpass in"), std::string::npos) << console;
  EXPECT_NE(file_text(dir / "out" / "a-refused" / "result.json").find("\"verdict\": \"xfail\""),
            std::string::npos);
  EXPECT_NE(file_text(dir / "out" / "b-holds" / "result.json").find("\"verdict\": \"xpass\""),
            std::string::npos);
  const std::string summary = file_text(dir / "out" / "summary.json");
  EXPECT_NE(summary.find("\"verdict\": \"xfail\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"verdict\": \"xpass\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("{\"metric\": \"telemetry_lost\", \"req\": \"TEL-1\""), std::string::npos)
      << summary;
  EXPECT_NE(summary.find("{\"id\": \"TEL-1\", \"statement\": "), std::string::npos) << summary;
  const std::string junit = file_text(dir / "out" / "junit.xml");
  EXPECT_NE(junit.find("<skipped message=\"xfail: the controller refuses"), std::string::npos)
      << junit;
  EXPECT_EQ(junit.find("<failure"), std::string::npos) << junit;
}

// A Monte Carlo case runs as its draws, each with its own plant seed and folder, and its verdict
// bounds statistics across them; --draws makes a smoke run of fewer.
TEST(BenchProcess, MonteCarloDrawsRunInTheirOwnFoldersAndFoldIntoOneVerdict) {
  const auto dir = test_dir();
  write_file(dir / "mc.yaml", R"(name: mc-hold
description: "Three typical mounts hold"
duration_s: 3
trajectory: {kind: hold, az_deg: 0, el_deg: 70}
monte_carlo: {draws: 3, seed: 50}
plant: {profile: typical}
criteria:
  - {metric: telemetry_lost, max: 0, over_draws: mean, req: TEL-1}
  - {metric: targets_outside_limits, max: 0, req: SAF-5}
)");
  const std::string out = (dir / "out").string();
  std::string console;
  const int status =
      run_command(std::string(ZENITH_BENCH_PATH) + " run " + (dir / "mc.yaml").string() +
                      " --jobs 2 --no-report --out " + out + " 2>&1",
                  console);
  ASSERT_TRUE(WIFEXITED(status)) << console;
  EXPECT_EQ(WEXITSTATUS(status), 0) << console;
  EXPECT_NE(console.find("1 case(s): 1 passed"), std::string::npos) << console;
  const std::string summary = file_text(dir / "out" / "summary.json");
  EXPECT_NE(summary.find("\"monte_carlo\": {\"draws\": 3, \"seed\": 50}"), std::string::npos)
      << summary;
  EXPECT_NE(summary.find("\"over_draws\": \"mean\", \"max\": 0, \"value\": 0, \"passed\": true, "
                         "\"draw_values\": [0, 0, 0]"),
            std::string::npos)
      << summary;
  for (int j = 0; j < 3; ++j) {
    const auto folder = dir / "out" / "mc-hold" / ("draw-0" + std::to_string(j));
    EXPECT_TRUE(std::filesystem::exists(folder / "telemetry.csv")) << folder;
    EXPECT_NE(file_text(folder / "plant.yaml").find("seed: " + std::to_string(50 + j)),
              std::string::npos)
        << file_text(folder / "plant.yaml");
    EXPECT_NE(summary.find("\"draw\": " + std::to_string(j) +
                           ", \"plant_seed\": " + std::to_string(50 + j) +
                           ", \"folder\": \"draw-0" + std::to_string(j) + "\""),
              std::string::npos)
        << summary;
  }
  console.clear();
  const int smoke =
      run_command(std::string(ZENITH_BENCH_PATH) + " run " + (dir / "mc.yaml").string() +
                      " --draws 1 --no-report --out " + (dir / "smoke").string() + " 2>&1",
                  console);
  ASSERT_TRUE(WIFEXITED(smoke)) << console;
  EXPECT_EQ(WEXITSTATUS(smoke), 0) << console;
  const std::string smoke_summary = file_text(dir / "smoke" / "summary.json");
  EXPECT_NE(smoke_summary.find("a smoke run: 1 of the case's 3 draws"), std::string::npos)
      << smoke_summary;
  EXPECT_FALSE(std::filesystem::exists(dir / "smoke" / "mc-hold" / "draw-01"));
}

// An unknown requirement is a validation error naming the file and line.
TEST(BenchProcess, AnUnknownRequirementIsInvalid) {
  const auto dir = test_dir();
  write_file(dir / "bad.yaml", R"(name: bad-req
description: "Names a requirement that does not exist"
duration_s: 3
trajectory: {kind: hold}
criteria:
  - {metric: telemetry_lost, max: 0, req: TEL-99}
)");
  const std::string command =
      std::string(ZENITH_BENCH_PATH) + " validate " + (dir / "bad.yaml").string() + " 2>&1";
  std::string console;
  const int status = run_command(command, console);
  ASSERT_TRUE(WIFEXITED(status)) << console;
  EXPECT_EQ(WEXITSTATUS(status), 2) << console;
  EXPECT_NE(console.find("bad.yaml:6: criterion on telemetry_lost: req TEL-99 is not in"),
            std::string::npos)
      << console;
}

// Real-time cases run after the virtual ones, one at a time, with nothing of the bench beside
// them; summary.json's UTC times show it. Two cases of each kind with --jobs 2.
TEST(BenchProcess, RealTimeCasesRunAloneAfterTheVirtualOnes) {
  const auto dir = test_dir();
  const std::string realtime =
      "time: realtime\nduration_s: 2\ntrajectory: {kind: hold, az_deg: "
      "0, el_deg: 80}\nplant: {profile: ideal}\nos_floor: false\n";
  const std::string virtual_time =
      "duration_s: 60\ntrajectory: {kind: hold, az_deg: 0, el_deg: 80}\nplant: {profile: ideal}\n";
  write_file(dir / "cases" / "a-realtime.yaml",
             "name: a-realtime\ndescription: \"r\"\n" + realtime);
  write_file(dir / "cases" / "b-virtual.yaml",
             "name: b-virtual\ndescription: \"v\"\n" + virtual_time);
  write_file(dir / "cases" / "c-realtime.yaml",
             "name: c-realtime\ndescription: \"r\"\n" + realtime);
  write_file(dir / "cases" / "d-virtual.yaml",
             "name: d-virtual\ndescription: \"v\"\n" + virtual_time);
  std::vector<std::string> args{ZENITH_BENCH_PATH,
                                "run",
                                (dir / "cases").string(),
                                "--out",
                                (dir / "out").string(),
                                "--no-report",
                                "--jobs",
                                "2",
                                "--bus",
                                "sim"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  std::ifstream summary(dir / "out" / "summary.json");
  std::stringstream text;
  text << summary.rdbuf();
  // name -> [started, ended], ISO 8601 UTC strings compare as times.
  std::map<std::string, std::pair<std::string, std::string>> when;
  const std::string json = text.str();
  for (std::size_t at = json.find("{\"name\": \""); at != std::string::npos;
       at = json.find("{\"name\": \"", at + 1)) {
    const auto field = [&](const std::string& key) {
      const auto k = json.find("\"" + key + "\": \"", at);
      const auto from = k + key.size() + 5;
      return json.substr(from, json.find('"', from) - from);
    };
    when[field("name")] = {field("started_utc"), field("ended_utc")};
  }
  ASSERT_EQ(when.size(), 4u) << json;
  for (const auto& [name, span] : when) {
    EXPECT_EQ(span.first.size(), 24u) << name << ": " << span.first;  // 2026-12-22T10:00:00.000Z
    EXPECT_LE(span.first, span.second) << name;
  }
  for (const char* rt : {"a-realtime", "c-realtime"}) {
    for (const auto& [other, span] : when) {
      if (other == rt) continue;
      const bool apart = span.second <= when[rt].first || when[rt].second <= span.first;
      EXPECT_TRUE(apart) << rt << " [" << when[rt].first << ", " << when[rt].second << "] overlaps "
                         << other << " [" << span.first << ", " << span.second << "]";
    }
  }
  EXPECT_GE(when["a-realtime"].first, when["b-virtual"].second) << "virtual cases first";
  EXPECT_GE(when["a-realtime"].first, when["d-virtual"].second) << "virtual cases first";
}

}  // namespace
