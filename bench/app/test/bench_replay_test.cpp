// zenith-bench replay end to end (issue 8 §4): a bench run's log replayed into the same
// controller agrees; with one gain changed it diverges and the first divergent cycle is named.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bench/cases/test/case_files.hpp"

extern char** environ;

namespace {

using zenith::bench::test::test_dir;
using zenith::bench::test::write_file;

constexpr const char* kCase = R"(name: replay-step
description: "A short step for the replay round trip"
duration_s: 6
trajectory: {kind: step, from: {az_deg: 0, el_deg: 80}, to: {az_deg: 40, el_deg: 70}, at_s: 1}
plant: {profile: typical, seed: 3}
)";

struct Result {
  int status = -1;
  std::string out;
};

Result bench(const std::vector<std::string>& args, const std::filesystem::path& out_file) {
  std::vector<std::string> all{ZENITH_BENCH_PATH};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  Result r;
  if (posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ) == 0) {
    int st = 0;
    waitpid(pid, &st, 0);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  }
  posix_spawn_file_actions_destroy(&fa);
  std::ifstream in(out_file);
  std::stringstream s;
  s << in.rdbuf();
  r.out = s.str();
  return r;
}

TEST(BenchReplay, ARunsLogReplaysIntoTheSameControllerWithoutDifference) {
  const auto dir = test_dir();
  write_file(dir / "replay-step.yaml", kCase);
  const Result run = bench(
      {"run", (dir / "replay-step.yaml").string(), "--out", (dir / "run").string(), "--no-report"},
      dir / "run.txt");
  ASSERT_EQ(run.status, 0) << run.out;
  const auto log = dir / "run" / "replay-step" / "bus.log";
  const Result same =
      bench({"replay", log.string(), "--out", (dir / "same").string()}, dir / "same.txt");
  EXPECT_EQ(same.status, 0) << same.out;
  EXPECT_NE(same.out.find("outputs agree over"), std::string::npos) << same.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "same" / "summary.json"));
  EXPECT_TRUE(std::filesystem::exists(dir / "same" / "replay.log"));

  // One integrator gain changed: the targets depart from the recorded ones.
  write_file(dir / "gain.yaml", "control:\n  gains: {ki_1_s: 12}\n");
  const Result gain = bench({"replay", log.string(), "--config", (dir / "gain.yaml").string(),
                             "--out", (dir / "gain").string()},
                            dir / "gain.txt");
  EXPECT_EQ(gain.status, 1) << gain.out;
  EXPECT_NE(gain.out.find("first divergence at cycle"), std::string::npos) << gain.out;
  EXPECT_NE(gain.out.find("target_pu"), std::string::npos) << gain.out;
}

TEST(BenchReplay, AnUnreadableLogIsExitStatusTwo) {
  const auto dir = test_dir();
  const Result missing =
      bench({"replay", (dir / "no-such.log").string(), "--out", (dir / "x").string()},
            dir / "missing.txt");
  EXPECT_EQ(missing.status, 2);
  write_file(dir / "garbage.log", "this is not\na candump log\n");
  const Result garbage =
      bench({"replay", (dir / "garbage.log").string(), "--out", (dir / "y").string()},
            dir / "garbage.txt");
  EXPECT_EQ(garbage.status, 2);
}

TEST(BenchReplay, AnImportedCaseReproducesAnEncoderDropoutAndTheReaction) {
  const auto dir = test_dir();
  write_file(dir / "dropout.yaml", R"(name: dropout
description: "Encoder 2 falls silent while holding"
duration_s: 8
trajectory: {kind: hold, az_deg: 90, el_deg: 80}
plant: {profile: typical, seed: 5}
faults:
  - {at_s: 5.005, target: encoder_2, kind: dropout}
)");
  const Result run = bench(
      {"run", (dir / "dropout.yaml").string(), "--out", (dir / "run").string(), "--no-report"},
      dir / "run.txt");
  ASSERT_EQ(run.status, 0) << run.out;
  const Result imported = bench({"import", (dir / "run" / "dropout" / "bus.log").string(), "--out",
                                 (dir / "imported.yaml").string()},
                                dir / "import.txt");
  ASSERT_EQ(imported.status, 0) << imported.out;
  std::ifstream in(dir / "imported.yaml");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("target: encoder_2, kind: dropout"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("kind: ephemeris"), std::string::npos) << text.str();
  // The imported case runs like any other: the controller sees the dropout and holds safely.
  const Result again = bench(
      {"run", (dir / "imported.yaml").string(), "--out", (dir / "again").string(), "--no-report"},
      dir / "again.txt");
  EXPECT_EQ(again.status, 0) << again.out;
  std::ifstream summary(dir / "again" / "summary.json");
  std::stringstream s;
  s << summary.rdbuf();
  EXPECT_NE(s.str().find("\"fault_detect_ms\": "), std::string::npos) << s.str();
  EXPECT_EQ(s.str().find("\"fault_detect_ms\": null"), std::string::npos) << s.str();
}

// A log that makes no valid case (10 ms of it: shorter than a case's start) is refused, and the
// file the user named keeps what it held; nothing is left behind beside it.
TEST(BenchReplay, AFailedImportLeavesTheExistingCaseAsItWas) {
  const auto dir = test_dir();
  write_file(dir / "short.log",
             "(0.000000) can0 080#\n(0.010000) can0 080#\n(0.011000) can0 191#0102030405060708\n");
  write_file(dir / "existing.yaml", "keep me\n");
  const Result imported =
      bench({"import", (dir / "short.log").string(), "--out", (dir / "existing.yaml").string()},
            dir / "import.txt");
  EXPECT_EQ(imported.status, 2) << imported.out;
  std::ifstream in(dir / "existing.yaml");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), "keep me\n");
  std::vector<std::string> left;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    left.push_back(e.path().filename().string());
  }
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"existing.yaml", "import.txt", "short.log"}));
}

}  // namespace
