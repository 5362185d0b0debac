// Recorded cycles against replayed ones: agreement, the first divergence, per-signal maxima,
// tolerances, missing outputs, cycle counts, and the JSON and console forms.
#include "bench/replay/compare.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "bench/replay/test/replay_test_util.hpp"

namespace zenith::bench::replay {
namespace {

using test::cycles;
using ::testing::HasSubstr;

const SignalDiff& signal(const Comparison& c, std::string_view name) {
  for (const SignalDiff& s : c.signals) {
    if (s.signal == name) return s;
  }
  throw std::out_of_range(std::string(name));
}

DriveOutput& drive(std::vector<ControllerCycle>& c, std::size_t k, int leg) {
  return *c[k].drives[static_cast<std::size_t>(leg - 1)];
}

TEST(Compare, IdenticalOutputsAgree) {
  const auto rec = cycles(1234);
  const Comparison c = compare(rec, rec);
  EXPECT_TRUE(c.agree);
  EXPECT_FALSE(c.first_divergent_cycle.has_value());
  EXPECT_EQ(c.recorded_cycles, 1234u);
  EXPECT_EQ(c.replayed_cycles, 1234u);
  EXPECT_EQ(c.compared_cycles, 1234u);
  ASSERT_EQ(c.signals.size(), 7u);
  for (const SignalDiff& s : c.signals) {
    EXPECT_EQ(s.max_abs_diff, 0) << s.signal;
    EXPECT_EQ(s.at_cycle, -1) << s.signal;
    EXPECT_EQ(s.cycles_over_tolerance, 0u) << s.signal;
  }
  EXPECT_EQ(describe(c), "outputs agree over 1234 cycles.");
}

TEST(Compare, TheSignalsInOrder) {
  const Comparison c = compare(cycles(1), cycles(1));
  std::vector<std::string> names;
  for (const SignalDiff& s : c.signals) names.push_back(s.signal);
  EXPECT_EQ(names, (std::vector<std::string>{
                       "sync.time_ns", "drive1.target_pu", "drive1.controlword", "drive2.target_pu",
                       "drive2.controlword", "drive3.target_pu", "drive3.controlword"}));
}

TEST(Compare, OneTargetChangedAtCycle512IsTheFirstDivergence) {
  const auto rec = cycles(1000);
  auto rep = rec;
  drive(rep, 512, 2).target_pu += 1830;
  const Comparison c = compare(rec, rep);
  EXPECT_FALSE(c.agree);
  ASSERT_TRUE(c.first_divergent_cycle.has_value());
  EXPECT_EQ(*c.first_divergent_cycle, 512);
  EXPECT_EQ(c.first_divergent_ns, rec[512].sync_ns);
  EXPECT_EQ(c.first_divergent_signal, "drive2.target_pu");
  EXPECT_EQ(c.first_divergent_diff, 1830);
  EXPECT_EQ(c.first_divergent_recorded, test::target_of(512, 2));
  EXPECT_EQ(c.first_divergent_replayed, test::target_of(512, 2) + 1830);

  const SignalDiff& s = signal(c, "drive2.target_pu");
  EXPECT_EQ(s.max_abs_diff, 1830);
  EXPECT_EQ(s.at_cycle, 512);
  EXPECT_EQ(s.at_recorded_ns, rec[512].sync_ns);
  EXPECT_EQ(s.cycles_over_tolerance, 1u);
  EXPECT_EQ(s.first_over_cycle, 512);
  EXPECT_EQ(signal(c, "drive1.target_pu").cycles_over_tolerance, 0u);
  EXPECT_EQ(signal(c, "drive2.controlword").cycles_over_tolerance, 0u);

  EXPECT_EQ(describe(c),
            "first divergence at cycle 512 (5.125 s in the log): drive2.target_pu differs by "
            "1830 pu (tolerance 0 pu): recorded 512200, replayed 514030; drive2.target_pu: "
            "largest 1830 pu at cycle 512 (5.125 s), 1 cycle over tolerance; 1000 cycles "
            "compared (log 1000, replay 1000).");
}

TEST(Compare, TheLargestDifferenceIsReportedWhereItHappened) {
  const auto rec = cycles(400);
  auto rep = rec;
  drive(rep, 100, 1).target_pu += 5;
  drive(rep, 300, 1).target_pu -= 40;
  drive(rep, 301, 1).target_pu -= 40;  // as large, later: the first stays
  const Comparison c = compare(rec, rep);
  EXPECT_EQ(*c.first_divergent_cycle, 100);
  EXPECT_EQ(c.first_divergent_diff, 5);
  const SignalDiff& s = signal(c, "drive1.target_pu");
  EXPECT_EQ(s.max_abs_diff, 40);
  EXPECT_EQ(s.at_cycle, 300);
  EXPECT_EQ(s.recorded_at_max, test::target_of(300, 1));
  EXPECT_EQ(s.replayed_at_max, test::target_of(300, 1) - 40);
  EXPECT_EQ(s.cycles_over_tolerance, 3u);
  EXPECT_EQ(s.first_over_cycle, 100);
}

TEST(Compare, DifferencesWithinToleranceAgreeButAreReported) {
  const auto rec = cycles(100);
  auto rep = rec;
  drive(rep, 50, 3).target_pu += 5;
  Tolerances t;
  t.target_pu = 5;
  const Comparison c = compare(rec, rep, t);
  EXPECT_TRUE(c.agree);
  EXPECT_EQ(signal(c, "drive3.target_pu").max_abs_diff, 5);
  EXPECT_EQ(signal(c, "drive3.target_pu").cycles_over_tolerance, 0u);
  EXPECT_EQ(describe(c),
            "outputs agree over 100 cycles; drive3.target_pu: largest 5 pu at cycle 50 "
            "(0.505 s).");
  t.target_pu = 4;
  EXPECT_FALSE(compare(rec, rep, t).agree);
}

TEST(Compare, PerDriveTargetTolerance) {
  const auto rec = cycles(10);
  auto rep = rec;
  drive(rep, 3, 2).target_pu += 100;
  drive(rep, 4, 1).target_pu += 1;
  Tolerances t;
  t.drive_target_pu[1] = 100;
  Comparison c = compare(rec, rep, t);
  EXPECT_EQ(c.first_divergent_signal, "drive1.target_pu");
  EXPECT_EQ(*c.first_divergent_cycle, 4);
  EXPECT_EQ(signal(c, "drive2.target_pu").tolerance, 100);
  t.target_pu = 1;
  EXPECT_TRUE(compare(rec, rep, t).agree);
}

TEST(Compare, ControlwordsCompareUnderTheMask) {
  const auto rec = cycles(20);
  auto rep = rec;
  drive(rep, 7, 1).controlword = 0x800F;  // a manufacturer-specific bit
  Comparison c = compare(rec, rep);
  EXPECT_FALSE(c.agree);
  EXPECT_EQ(c.first_divergent_signal, "drive1.controlword");
  EXPECT_EQ(*c.first_divergent_cycle, 7);
  EXPECT_EQ(c.first_divergent_recorded, 0x000F);
  EXPECT_EQ(c.first_divergent_replayed, 0x800F);
  EXPECT_THAT(describe(c), HasSubstr("drive1.controlword differs: recorded 0x000F, replayed "
                                     "0x800F (mask 0xFFFF)"));

  Tolerances t;
  t.controlword_mask = 0x027F;
  c = compare(rec, rep, t);
  EXPECT_TRUE(c.agree);
  EXPECT_EQ(signal(c, "drive1.controlword").mask, 0x027F);

  drive(rep, 9, 1).controlword = 0x0007;  // enable operation cleared: inside the mask
  c = compare(rec, rep, t);
  EXPECT_FALSE(c.agree);
  EXPECT_EQ(*c.first_divergent_cycle, 9);
  EXPECT_EQ(signal(c, "drive1.controlword").cycles_over_tolerance, 1u);

  t.drive_controlword_mask[0] = 0x0000;
  EXPECT_TRUE(compare(rec, rep, t).agree);
}

TEST(Compare, SyncTimingIsTheTimeAfterSyncZero) {
  const auto rec = cycles(500);
  // A replay on another clock: the same timing shifted by 3 s agrees.
  EXPECT_TRUE(compare(rec, cycles(500, 3'005'000'000)).agree);

  auto rep = rec;
  for (std::size_t k = 200; k < rep.size(); ++k) rep[k].sync_ns += 80'000;  // one late SYNC
  Comparison c = compare(rec, rep);
  EXPECT_FALSE(c.agree);
  EXPECT_EQ(*c.first_divergent_cycle, 200);
  EXPECT_EQ(c.first_divergent_signal, "sync.time_ns");
  EXPECT_EQ(c.first_divergent_diff, 80'000);
  EXPECT_EQ(c.first_divergent_recorded, 200 * test::kCycleNs);
  EXPECT_EQ(c.first_divergent_replayed, 200 * test::kCycleNs + 80'000);
  EXPECT_EQ(signal(c, "sync.time_ns").cycles_over_tolerance, 300u);
  EXPECT_EQ(signal(c, "sync.time_ns").tolerance, 50'000);
  EXPECT_THAT(describe(c), HasSubstr("sync.time_ns differs by 80.0 µs (tolerance 50.0 µs): "
                                     "recorded 2000.000 ms, replayed 2000.080 ms"));

  Tolerances t;
  t.sync_period_ns = 80'000;
  c = compare(rec, rep, t);
  EXPECT_TRUE(c.agree);
  EXPECT_EQ(signal(c, "sync.time_ns").max_abs_diff, 80'000);
  EXPECT_THAT(describe(c), HasSubstr("sync.time_ns: largest 80.0 µs at cycle 200"));
}

TEST(Compare, AnOutputMissingOnOneSideIsADivergenceOfThatDrive) {
  const auto rec = cycles(100);
  auto rep = rec;
  rep[40].drives[2].reset();
  Comparison c = compare(rec, rep);
  EXPECT_FALSE(c.agree);
  EXPECT_EQ(*c.first_divergent_cycle, 40);
  EXPECT_EQ(c.first_divergent_signal, "drive3.target_pu");
  EXPECT_EQ(c.first_divergent_recorded, test::target_of(40, 3));
  EXPECT_FALSE(c.first_divergent_replayed.has_value());
  for (const char* name : {"drive3.target_pu", "drive3.controlword"}) {
    EXPECT_EQ(signal(c, name).missing_cycles, 1u) << name;
    EXPECT_EQ(signal(c, name).cycles_over_tolerance, 1u) << name;
    EXPECT_EQ(signal(c, name).max_abs_diff, 0) << name;  // no pair to subtract
  }
  EXPECT_THAT(describe(c), HasSubstr("drive3.target_pu missing in the replay (recorded 40300)"));

  // The other way round, and absent on both sides is no difference.
  c = compare(rep, rec);
  EXPECT_THAT(describe(c), HasSubstr("drive3.target_pu missing in the log (replayed 40300)"));
  EXPECT_TRUE(compare(rep, rep).agree);
}

TEST(Compare, AnOutputMissingInTheLastCycleOfEitherSideIsNoDivergence) {
  // The last cycle has no closing SYNC: the log or the replay may end before its RPDOs.
  const auto rec = cycles(100);
  auto rep = rec;
  rep[99].drives = {};
  EXPECT_TRUE(compare(rec, rep).agree);
  EXPECT_TRUE(compare(rep, rec).agree);
  // ... but a value present on both sides there is still compared.
  rep = rec;
  drive(rep, 99, 1).target_pu += 1;
  EXPECT_FALSE(compare(rec, rep).agree);
  // The replay's last cycle when it is shorter by one.
  auto shorter = rec;
  shorter.pop_back();
  shorter[98].drives = {};
  EXPECT_TRUE(compare(rec, shorter).agree);
}

TEST(Compare, CycleCountsMayDifferByOneAtTheEnd) {
  const auto rec = cycles(100);
  for (const std::size_t n : {99u, 101u}) {
    const Comparison c = compare(rec, cycles(n));
    EXPECT_TRUE(c.agree) << n;
    EXPECT_EQ(c.compared_cycles, std::min<std::size_t>(n, 100)) << n;
    EXPECT_EQ(c.replayed_cycles, n);
    EXPECT_EQ(c.recorded_cycles, 100u);
  }
  EXPECT_EQ(describe(compare(rec, cycles(99))),
            "outputs agree over 99 cycles (the log has 100, the replay 99: within the slack of "
            "1 at the end).");
}

TEST(Compare, CycleCountsFartherApartDiverge) {
  const auto rec = cycles(100);
  Comparison c = compare(rec, cycles(98));
  EXPECT_FALSE(c.agree);
  EXPECT_EQ(c.compared_cycles, 98u);
  EXPECT_EQ(*c.first_divergent_cycle, 98);
  EXPECT_EQ(c.first_divergent_signal, "cycles");
  EXPECT_EQ(c.first_divergent_ns, rec[98].sync_ns);
  EXPECT_EQ(c.first_divergent_recorded, 100);
  EXPECT_EQ(c.first_divergent_replayed, 98);
  EXPECT_EQ(describe(c),
            "first divergence at cycle 98 (0.985 s in the log): the log has 100 cycles, the "
            "replay 98 (slack 1); 98 cycles compared (log 100, replay 98).");

  // A longer replay: the cycle's time in the log is the replayed SYNC moved there.
  c = compare(rec, cycles(103, 7'000'000'000));
  EXPECT_EQ(*c.first_divergent_cycle, 100);
  EXPECT_EQ(c.first_divergent_ns, rec[0].sync_ns + 100 * test::kCycleNs);

  Tolerances t;
  t.cycle_count_slack = 3;
  EXPECT_TRUE(compare(rec, cycles(103), t).agree);
  t.cycle_count_slack = 0;
  EXPECT_FALSE(compare(rec, cycles(99), t).agree);

  // A divergence in the common part comes first.
  auto rep = cycles(50);
  drive(rep, 10, 1).controlword = 0;
  c = compare(rec, rep);
  EXPECT_EQ(*c.first_divergent_cycle, 10);
  EXPECT_EQ(c.first_divergent_signal, "drive1.controlword");
}

TEST(Compare, NoCyclesOnEitherSide) {
  Comparison c = compare({}, {});
  EXPECT_TRUE(c.agree);
  EXPECT_EQ(c.compared_cycles, 0u);
  EXPECT_EQ(describe(c), "no controller cycles to compare (no SYNC on one side or both).");
  c = compare(cycles(5), {});
  EXPECT_FALSE(c.agree);
  EXPECT_EQ(*c.first_divergent_cycle, 0);
  EXPECT_EQ(c.first_divergent_signal, "cycles");
}

TEST(Compare, ToJson) {
  const auto rec = cycles(1000);
  auto rep = rec;
  drive(rep, 512, 2).target_pu += 1830;
  rep[600].drives[0].reset();
  Tolerances t;
  t.controlword_mask = 0x027F;
  t.drive_target_pu[2] = 7;
  const auto j = nlohmann::json::parse(to_json(compare(rec, rep, t)));
  EXPECT_EQ(j["agree"], false);
  EXPECT_EQ(j["recorded_cycles"], 1000);
  EXPECT_EQ(j["replayed_cycles"], 1000);
  EXPECT_EQ(j["compared_cycles"], 1000);
  EXPECT_EQ(j["first_divergence"]["cycle"], 512);
  EXPECT_EQ(j["first_divergence"]["recorded_ns"], rec[512].sync_ns);
  EXPECT_EQ(j["first_divergence"]["signal"], "drive2.target_pu");
  EXPECT_EQ(j["first_divergence"]["diff"], 1830.0);
  EXPECT_EQ(j["first_divergence"]["recorded"], 512200);
  EXPECT_EQ(j["first_divergence"]["replayed"], 514030);
  ASSERT_EQ(j["signals"].size(), 7u);
  const auto& d2 = j["signals"][3];
  EXPECT_EQ(d2["signal"], "drive2.target_pu");
  EXPECT_EQ(d2["max_abs_diff"], 1830.0);
  EXPECT_EQ(d2["at_cycle"], 512);
  EXPECT_EQ(d2["cycles_over_tolerance"], 1);
  EXPECT_EQ(d2["tolerance"], 0.0);
  const auto& d1 = j["signals"][1];
  EXPECT_TRUE(d1["at_cycle"].is_null());
  EXPECT_EQ(d1["missing_cycles"], 1);
  EXPECT_EQ(d1["first_over_cycle"], 600);
  EXPECT_EQ(j["signals"][2]["mask"], 0x027F);
  EXPECT_EQ(j["tolerances"]["controlword_mask"], 0x027F);
  EXPECT_EQ(j["tolerances"]["sync_ns"], 50'000);
  EXPECT_EQ(j["tolerances"]["cycles"], 1);
  EXPECT_EQ(j["tolerances"]["drive3.target_pu"], 7);

  const auto agree = nlohmann::json::parse(to_json(compare(rec, rec)));
  EXPECT_EQ(agree["agree"], true);
  EXPECT_TRUE(agree["first_divergence"].is_null());
}

TEST(Compare, EndToEndFromTwoLogs) {
  // A recorded run and a replay that sends drive 2 a different target in cycle 512 only.
  const auto dir = test::test_dir();
  const RecordedLog recorded = load_log(test::synthetic_run(600).write(dir / "recorded.log"));
  const RecordedLog replayed =
      load_log(test::synthetic_run(600, 512, 2, 1830).write(dir / "replayed.log"));
  const ControllerOutput rec = controller_cycles(recorded.frames);
  const ControllerOutput rep = controller_cycles(replayed.frames);
  ASSERT_EQ(rec.cycles.size(), 600u);
  const Comparison c = compare(rec.cycles, rep.cycles);
  EXPECT_FALSE(c.agree);
  EXPECT_EQ(*c.first_divergent_cycle, 512);
  EXPECT_EQ(c.first_divergent_signal, "drive2.target_pu");
  EXPECT_EQ(c.first_divergent_diff, 1830);
  EXPECT_EQ(c.first_divergent_ns, 5'125'000'000);
  EXPECT_EQ(signal(c, "drive2.target_pu").cycles_over_tolerance, 1u);
  EXPECT_EQ(signal(c, "sync.time_ns").max_abs_diff, 0);
  EXPECT_TRUE(compare(rec.cycles, controller_cycles(recorded.frames).cycles).agree);
}

}  // namespace
}  // namespace zenith::bench::replay
