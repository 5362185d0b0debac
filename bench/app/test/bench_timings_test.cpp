// The bench says where each run's wall time went (--timings, summary.json's phases_s), and
// virtual-time cases take the machine's CPU slots: by default a CPU each, pinned, when two or more
// go at once, every CPU for a case alone; with --cpus-per-case 2, a case at a time per two CPUs.
#include <gtest/gtest.h>
#include <sched.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "bench/app/test/bench_command.hpp"
#include "bench/cases/test/case_files.hpp"

namespace {

using zenith::bench::test::file_text;
using zenith::bench::test::run_command;
using zenith::bench::test::test_dir;
using zenith::bench::test::write_file;

std::string hold_case(const std::string& name) {
  return "name: " + name +
         "\ndescription: \"Holds for two seconds\"\nduration_s: 2\n"
         "trajectory: {kind: hold, az_deg: 0, el_deg: 70}\nplant: {profile: ideal}\n";
}

int allowed_cpu_count() {
  cpu_set_t set;
  CPU_ZERO(&set);
  return sched_getaffinity(0, sizeof(set), &set) == 0 ? CPU_COUNT(&set) : 0;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

struct Campaign {
  nlohmann::json summary;
  std::set<std::string> placements;  ///< the distinct "placement: CPUs ..." notes
  /// Each case's start, and when its run was recorded (its slot freed), in seconds of the day.
  std::vector<std::pair<double, double>> spans;
};

// Two holds with --jobs `jobs` and `extra`; each run's phases checked against its wall time.
Campaign run_two_holds(const std::string& extra, int jobs = 2) {
  const auto dir = test_dir();
  write_file(dir / "cases" / "a.yaml", hold_case("hold-a"));
  write_file(dir / "cases" / "b.yaml", hold_case("hold-b"));
  std::string console;
  // Slots of its own: other tests' benches, which share the machine's, must not decide where
  // these cases run.
  const int status = run_command(
      "ZENITH_CPU_SLOTS_DIR=" + (dir / "slots").string() + " " + std::string(ZENITH_BENCH_PATH) +
          " run --no-report --timings --jobs " + std::to_string(jobs) + " " + extra + " " +
          (dir / "cases").string() + " --out " + (dir / "out").string() + " 2>&1",
      console);
  EXPECT_EQ(status, 0) << console;
  EXPECT_EQ(count(console, ": phases: prepare "), 2u) << console;
  EXPECT_EQ(count(console, "phases over the campaign's runs, summed: prepare "), 1u) << console;

  Campaign out;
  out.summary = nlohmann::json::parse(file_text(dir / "out" / "summary.json"));
  for (const auto& c : out.summary["cases"]) {
    const std::string utc = c["started_utc"].get<std::string>();  // 2026-12-23T17:33:54.842Z
    const double start = std::stod(utc.substr(11, 2)) * 3600 + std::stod(utc.substr(14, 2)) * 60 +
                         std::stod(utc.substr(17, 6));
    const auto& p = c["phases_s"];
    out.spans.emplace_back(start, start + p["prepare"].get<double>() + p["start"].get<double>() +
                                      p["run"].get<double>() + p["drain"].get<double>());
    double sum = 0;
    for (const char* phase : {"calibrate", "prepare", "start", "run", "drain", "write", "judge"}) {
      EXPECT_TRUE(p[phase].is_number()) << phase << ": " << c.dump();
      EXPECT_GE(p.value(phase, -1.0), 0.0) << phase;
      sum += p.value(phase, 0.0);
    }
    // Write and judge run side by side: the longer of the two counts.
    sum -= std::min(p.value("write", 0.0), p.value("judge", 0.0));
    EXPECT_GT(p["start"].get<double>(), 0.0);
    EXPECT_GT(p["run"].get<double>(), 0.0);
    EXPECT_GT(p["shutdown"].get<double>(), 0.0);
    // Shutdown runs beside write and judge; the rest follow each other within the run.
    EXPECT_LE(sum, c["wall_s"].get<double>() + 1e-3) << c.dump();
    for (const auto& n : c.value("notes", nlohmann::json::array())) {
      const std::string note = n.get<std::string>();
      if (note.rfind("placement: CPUs ", 0) == 0) out.placements.insert(note);
    }
  }
  EXPECT_EQ(out.spans.size(), 2u);
  return out;
}

TEST(BenchTimings, TwoRunsTakeACpuEachByDefault) {
  const Campaign c = run_two_holds("");
  if (allowed_cpu_count() < 2) GTEST_SKIP() << "one CPU: one slot of it";
  // Two slots of a CPU each: each case pinned to its own.
  EXPECT_EQ(c.placements.size(), 2u) << c.summary.dump(1);
  for (const auto& p : c.placements) {
    EXPECT_NE(p.find("of " + std::to_string(allowed_cpu_count()) + ")"), std::string::npos) << p;
  }
}

// One at a time, a case takes every CPU, where its participants spin; its end is unpinned.
TEST(BenchTimings, OneAtATimeACaseTakesEveryCpu) {
  const Campaign c = run_two_holds("", 1);
  EXPECT_TRUE(c.placements.empty()) << c.summary.dump(1);
  auto spans = c.spans;
  std::sort(spans.begin(), spans.end());
  ASSERT_EQ(spans.size(), 2u);
  EXPECT_LE(spans[0].second, spans[1].first + 0.002) << "one at a time: " << c.summary.dump(1);
}

TEST(BenchTimings, WithTwoCpusPerCaseOneCaseRunsAtATimeOnTwoCpus) {
  const Campaign c = run_two_holds("--cpus-per-case 2");
  if (allowed_cpu_count() >= 4) {
    // Two slots: the two cases side by side, each on a pair of its own.
    EXPECT_EQ(c.placements.size(), 2u) << c.summary.dump(1);
  } else {
    // One slot (two CPUs or one): the second case waited until the first was recorded,
    // despite --jobs 2 (the millisecond stamps' rounding aside).
    EXPECT_TRUE(c.placements.empty()) << c.summary.dump(1);
    auto spans = c.spans;
    std::sort(spans.begin(), spans.end());
    ASSERT_EQ(spans.size(), 2u);
    EXPECT_LE(spans[0].second, spans[1].first + 0.002) << c.summary.dump(1);
  }
}

}  // namespace
