// zenith-bench replay and import end to end: a bench run's log replayed into the same controller
// agrees; with one gain changed it diverges and the first divergent cycle is named. And what a
// hostile user gives them: FIFOs for files, logs going back in time, 20 MB lines, logs of other
// buses, an import over an existing case.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>

#include <fmt/format.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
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
  int status = -1;  ///< the exit status; 128 + signal; -2: killed after the deadline
  std::string out;
  std::string err;
};

std::string file_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// zenith-bench with `args`, its stdout in `out_file` and its stderr beside it; killed when it
// outlives `deadline` (a command that blocks on its input is a failure, not a hung suite).
Result bench(const std::vector<std::string>& args, const std::filesystem::path& out_file,
             std::chrono::seconds deadline = std::chrono::seconds(600)) {
  std::vector<std::string> all{ZENITH_BENCH_PATH};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::filesystem::path err_file = out_file.string() + ".stderr";
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  Result r;
  if (posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ) == 0) {
    const auto end = std::chrono::steady_clock::now() + deadline;
    int st = 0;
    while (waitpid(pid, &st, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > end) {
        kill(pid, SIGKILL);
        waitpid(pid, &st, 0);
        st = -1;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    r.status = st == -1 ? -2 : (WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st));
  }
  posix_spawn_file_actions_destroy(&fa);
  r.out = file_text(out_file);
  r.err = file_text(err_file);
  std::filesystem::remove(err_file);
  return r;
}

// A log of the plant's bus as candump -L writes it: `seconds` of SYNC and the three encoders'
// positions every 10 ms, the drives' status after them.
std::string plant_log(int seconds, std::int64_t start_us = 0) {
  std::string text;
  for (int k = 0; k < seconds * 100; ++k) {
    const std::int64_t t = start_us + k * 10'000;
    const auto line = [&](std::int64_t at_us, const char* frame) {
      text += fmt::format("({}.{:06d}) can0 {}\n", at_us / 1'000'000, at_us % 1'000'000, frame);
    };
    line(t, "080#");
    line(t + 401, "191#39300000");
    line(t + 402, "192#39300000");
    line(t + 403, "193#39300000");
    line(t + 601, "181#370200000000");
  }
  return text;
}

std::vector<std::string> files_in(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

constexpr auto kQuick = std::chrono::seconds(20);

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

// A log that makes no valid case (10 ms of it: shorter than the shortest case) is refused even
// with --force, and the file the user named keeps what it held; nothing is left behind beside it.
TEST(BenchReplay, AFailedImportLeavesTheExistingCaseAsItWas) {
  const auto dir = test_dir();
  write_file(dir / "short.log",
             "(0.000000) can0 080#\n(0.010000) can0 080#\n(0.011000) can0 191#0102030405060708\n");
  write_file(dir / "existing.yaml", "keep me\n");
  const Result imported = bench({"import", (dir / "short.log").string(), "--out",
                                 (dir / "existing.yaml").string(), "--force"},
                                dir / "import.txt", kQuick);
  EXPECT_EQ(imported.status, 2) << imported.err;
  EXPECT_NE(imported.err.find("the case made of the log does not load"), std::string::npos)
      << imported.err;
  EXPECT_EQ(file_text(dir / "existing.yaml"), "keep me\n");
  EXPECT_EQ(files_in(dir), (std::vector<std::string>{"existing.yaml", "import.txt", "short.log"}));
}

TEST(BenchImport, AnExistingCaseOrTableIsReplacedOnlyWithForce) {
  const auto dir = test_dir();
  write_file(dir / "field.log", plant_log(3));
  write_file(dir / "existing.yaml", "keep me\n");
  const Result refused =
      bench({"import", (dir / "field.log").string(), "--out", (dir / "existing.yaml").string()},
            dir / "refused.txt", kQuick);
  EXPECT_EQ(refused.status, 2) << refused.err;
  EXPECT_EQ(refused.err, "zenith-bench import: " + (dir / "existing.yaml").string() +
                             " exists: give --force to replace it\n");
  EXPECT_EQ(file_text(dir / "existing.yaml"), "keep me\n");
  // Its table alone is enough to refuse.
  write_file(dir / "new.csv", "t_s,az_deg,el_deg\n");
  const Result table =
      bench({"import", (dir / "field.log").string(), "--out", (dir / "new.yaml").string()},
            dir / "table.txt", kQuick);
  EXPECT_EQ(table.status, 2) << table.err;
  EXPECT_NE(table.err.find("new.csv exists: give --force"), std::string::npos) << table.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "new.yaml"));

  // With --force, the new case replaces the old by a rename: a hard link to the old file still
  // holds the old text (it was not written over in place).
  ASSERT_EQ(::link((dir / "existing.yaml").c_str(), (dir / "old-link").c_str()), 0);
  const Result forced = bench({"import", (dir / "field.log").string(), "--out",
                               (dir / "existing.yaml").string(), "--force"},
                              dir / "forced.txt", kQuick);
  EXPECT_EQ(forced.status, 0) << forced.err;
  EXPECT_NE(file_text(dir / "existing.yaml").find("name: existing"), std::string::npos);
  EXPECT_EQ(file_text(dir / "old-link"), "keep me\n");
  const Result valid =
      bench({"validate", (dir / "existing.yaml").string()}, dir / "validate.txt", kQuick);
  EXPECT_EQ(valid.status, 0) << valid.err;
  EXPECT_EQ(files_in(dir), (std::vector<std::string>{"existing.csv", "existing.yaml", "field.log",
                                                     "forced.txt", "new.csv", "old-link",
                                                     "refused.txt", "table.txt", "validate.txt"}));
}

// A log of another bus (none of the node map's drives and encoders in it) used to become an
// empty hold case, exit 0.
TEST(BenchImport, ALogWithNoneOfThePlantsNodesIsRefused) {
  const auto dir = test_dir();
  std::string other;
  for (int k = 0; k < 300; ++k) {
    other += fmt::format("(10.{:06d}) can0 123#0102\n(10.{:06d}) can0 456#03\n", k * 1000,
                         k * 1000 + 500);
  }
  write_file(dir / "other.log", other);
  const Result imported =
      bench({"import", (dir / "other.log").string(), "--out", (dir / "other.yaml").string()},
            dir / "import.txt", kQuick);
  EXPECT_EQ(imported.status, 2) << imported.err;
  EXPECT_NE(imported.err.find("none of the plant's nodes (drives 0x01 0x02 0x03, encoders 0x11 "
                              "0x12 0x13, the default node map) sends in it (600 frames, 600 of "
                              "unknown identifiers, 0 of the controller): a log of another bus?"),
            std::string::npos)
      << imported.err;
  EXPECT_EQ(files_in(dir), (std::vector<std::string>{"import.txt", "other.log"}));
}

// A FIFO (or a device) where a file is expected used to block validate, run, replay and import
// until a writer came.
TEST(BenchInput, AFifoForAnyInputFileIsRefusedAtOnce) {
  const auto dir = test_dir();
  const auto fifo = dir / "input.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  write_file(dir / "field.log", plant_log(3));
  const std::vector<std::vector<std::string>> commands = {
      {"validate", fifo.string()},
      {"run", fifo.string(), "--out", (dir / "run").string(), "--no-report"},
      {"replay", fifo.string(), "--out", (dir / "replay").string()},
      {"replay", (dir / "field.log").string(), "--case", fifo.string(), "--out",
       (dir / "replay").string()},
      {"import", fifo.string(), "--out", (dir / "imported.yaml").string()},
      {"validate", "/dev/zero"},
      // A run folder's `case_file` beside the log names the case that made it.
      {"replay", (dir / "beside" / "bus.log").string(), "--out", (dir / "replay").string()},
  };
  write_file(dir / "beside" / "bus.log", plant_log(3));
  ASSERT_EQ(::mkfifo((dir / "beside" / "case_file").c_str(), 0600), 0);
  for (const auto& args : commands) {
    const Result r = bench(args, dir / "out.txt", kQuick);
    EXPECT_EQ(r.status, 2) << args[0] << " " << args[1] << ": " << r.err;
    const bool said =
        r.err.find("it is a FIFO, not a regular file") != std::string::npos ||
        r.err.find("it is a character device, not a regular file") != std::string::npos;
    EXPECT_TRUE(said) << args[0] << " " << args[1] << ": " << r.err;
  }
}

// A duration of 1e12 s used to validate, and run then died reserving its recording.
TEST(BenchInput, ValidateRefusesWhatRunCannotDo) {
  const auto dir = test_dir();
  const auto path = write_file(dir / "forever.yaml",
                               "name: forever\ndescription: x\nduration_s: 1e12\ntrajectory: "
                               "{kind: hold}\n");
  const Result r = bench({"validate", path.string()}, dir / "validate.txt", kQuick);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(path.string() + ":3: duration_s: expected at most 7200 s, got \"1e12\""),
            std::string::npos)
      << r.err;
}

// Timestamps going back used to replay as "diverges at cycle 0"; they are the log's fault, said
// where.
TEST(BenchInput, ALogGoingBackInTimeIsRefusedWithBothTimestamps) {
  const auto dir = test_dir();
  // Two recordings joined: the second starts 2 s before the first ended.
  write_file(dir / "joined.log", plant_log(3) + plant_log(3, 1'000'000));
  for (const char* command : {"replay", "import"}) {
    const Result r =
        bench({command, (dir / "joined.log").string(), "--out", (dir / "out.yaml").string()},
              dir / "out.txt", kQuick);
    EXPECT_EQ(r.status, 2) << command << ": " << r.err;
    EXPECT_NE(r.err.find((dir / "joined.log").string() +
                         ":1501: timestamp (1.000000) is before (2.990601), the previous frame "
                         "on can0 (line 1500)"),
              std::string::npos)
        << command << ": " << r.err;
  }
}

// A 20 MB line used to come back whole on stderr.
TEST(BenchInput, AHugeLogLineIsEchoedAsAnExcerpt) {
  const auto dir = test_dir();
  write_file(dir / "huge.log", plant_log(3) + "(3.000000) can0 " + std::string(20 << 20, '7') +
                                   "\n" + plant_log(1, 3'010'000));
  const Result r =
      bench({"import", (dir / "huge.log").string(), "--out", (dir / "huge.yaml").string()},
            dir / "import.txt", kQuick);
  EXPECT_EQ(r.status, 0) << r.err.substr(0, 2000);
  EXPECT_NE(r.err.find("huge.log:1501: a line of 20971536 bytes, longer than a candump -L line "
                       "can be (1024): \"(3.000000) can0 7777"),
            std::string::npos)
      << r.err.substr(0, 2000);
  EXPECT_NE(r.err.find("7777…\" (20971536 bytes) (skipped)"), std::string::npos)
      << r.err.substr(0, 2000);
  EXPECT_LT(r.err.size(), 1000u);
}

}  // namespace
