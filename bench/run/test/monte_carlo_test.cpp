#include "bench/run/monte_carlo.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>

#include "tools/config/yaml_reader.hpp"

namespace zenith::bench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TestCase monte_carlo_case(const std::string& name, int draws, std::int64_t seed) {
  TestCase c;
  c.name = name;
  c.source = "cases/" + name + ".yaml";
  c.duration_s = 10;
  c.plant.node = YAML::Load("{profile: typical}");
  c.monte_carlo = MonteCarlo{draws, seed, 3};
  Criterion rms;
  rms.metric = "pointing_error_rms_deg";
  rms.value = 0.05;
  rms.over_draws = OverDraws::kP95;
  c.criteria.push_back(rms);
  return c;
}

CriterionResult result(double value, double limit, const char* bound = "max") {
  CriterionResult r;
  r.metric = "pointing_error_rms_deg";
  r.bound = bound;
  r.limit = limit;
  r.value = value;
  r.passed = r.bound == "max" ? value <= limit : value >= limit;
  r.statistic = OverDraws::kP95;
  return r;
}

CaseOutcome draw_outcome(double value, double limit = 0.05) {
  CaseOutcome o;
  o.verdict = value <= limit ? Verdict::kPass : Verdict::kFail;
  o.criteria.push_back(result(value, limit));
  o.wall_s = 1.5;
  o.started_utc = "2026-01-01T00:00:01.000Z";
  o.ended_utc = "2026-01-01T00:00:02.000Z";
  o.time = "virtual";
  o.bus = "sim";
  return o;
}

TEST(MonteCarlo, DrawFoldersAreAsWideAsTheLastDrawNeeds) {
  EXPECT_EQ(draw_folder(7, 20), "draw-07");
  EXPECT_EQ(draw_folder(0, 1), "draw-00");
  EXPECT_EQ(draw_folder(5, 101), "draw-005");
  EXPECT_EQ(draw_folder(99, 100), "draw-99");
}

TEST(MonteCarlo, DrawJHasThePlantSeedSeedPlusJ) {
  const MonteCarlo mc{20, 100, 1};
  EXPECT_EQ(draw_seed(mc, 0), 100);
  EXPECT_EQ(draw_seed(mc, 7), 107);
}

TEST(MonteCarlo, StatisticsAcrossDraws) {
  const std::vector<double> v = {0.3, 0.1, 0.2, 0.5, 0.4};
  EXPECT_DOUBLE_EQ(over_draws(OverDraws::kMax, true, v), 0.5);
  EXPECT_DOUBLE_EQ(over_draws(OverDraws::kMin, true, v), 0.1);
  EXPECT_DOUBLE_EQ(over_draws(OverDraws::kMean, true, v), 0.3);
  EXPECT_DOUBLE_EQ(over_draws(OverDraws::kWorst, true, v), 0.5);
  EXPECT_DOUBLE_EQ(over_draws(OverDraws::kWorst, false, v), 0.1);
  // Nearest rank: of 20 values the 19th, so one draw in twenty may lie beyond.
  std::vector<double> twenty;
  for (int i = 1; i <= 20; ++i) twenty.push_back(i);
  EXPECT_DOUBLE_EQ(over_draws(OverDraws::kP95, true, twenty), 19.0);
  EXPECT_DOUBLE_EQ(over_draws(OverDraws::kP95, true, v), 0.5);  // ceil(4.75) = 5th of 5
  EXPECT_TRUE(std::isnan(over_draws(OverDraws::kMean, true, {0.1, kNaN})));
  EXPECT_TRUE(std::isnan(over_draws(OverDraws::kMax, true, {})));
  EXPECT_STREQ(to_string(OverDraws::kWorst, true), "max");
  EXPECT_STREQ(to_string(OverDraws::kWorst, false), "min");
  EXPECT_STREQ(to_string(OverDraws::kP95, true), "p95");
}

TEST(MonteCarlo, EachDrawIsARunWithItsOwnSeedFolderAndPlantSection) {
  TestCase plain;
  plain.name = "plain";
  const std::vector<TestCase> cases = {plain, monte_carlo_case("mc", 3, 40)};
  const ExpandedCampaign x = expand_draws(cases);
  ASSERT_EQ(x.runs.size(), 4u);
  EXPECT_EQ(x.runs[0].name, "plain");
  EXPECT_EQ(x.origin[0].draw, -1);
  for (int j = 0; j < 3; ++j) {
    const TestCase& r = x.runs[1 + j];
    EXPECT_EQ(r.name, "mc/" + draw_folder(j, 3));
    EXPECT_EQ(x.origin[1 + j].case_index, 1u);
    EXPECT_EQ(x.origin[1 + j].draw, j);
    EXPECT_FALSE(r.monte_carlo.has_value());
    EXPECT_EQ(r.plant_seed, 40 + j);
    EXPECT_EQ(r.plant.node["seed"].as<int>(), 40 + j);
    EXPECT_EQ(r.plant.node["profile"].as<std::string>(), "typical");
  }
  // The draws' plant sections are copies, not views of the case's.
  EXPECT_FALSE(cases[1].plant.node["seed"]);
  EXPECT_EQ(expand_draws(cases, 2).runs.size(), 3u);
}

TEST(MonteCarlo, ADrawComparesWithTheSameDrawOfTheOtherCase) {
  TestCase joint = monte_carlo_case("joint", 2, 5);
  TestCase workspace = monte_carlo_case("workspace", 2, 5);
  Comparison cmp;
  cmp.metric = "pointing_error_rms_deg";
  cmp.against = "joint";
  cmp.ratio = 0.2;
  cmp.line = 9;
  workspace.comparisons.push_back(cmp);
  const ExpandedCampaign x = expand_draws({joint, workspace});
  ASSERT_EQ(x.runs.size(), 4u);
  EXPECT_EQ(x.runs[2].comparisons.at(0).against, "joint/draw-00");
  EXPECT_EQ(x.runs[3].comparisons.at(0).against, "joint/draw-01");

  // Other mounts would make the ratio meaningless: another seed is refused, naming the line.
  TestCase other_seed = monte_carlo_case("joint", 2, 6);
  try {
    expand_draws({other_seed, workspace});
    FAIL() << "expected an error";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("cases/workspace.yaml:9: criteria.against"),
              std::string::npos)
        << e.what();
  }
  TestCase single;
  single.name = "joint";
  EXPECT_THROW(expand_draws({single, workspace}), config::ConfigError);
  TestCase plain;
  plain.name = "plain";
  plain.comparisons.push_back(cmp);
  EXPECT_THROW(expand_draws({joint, plain}), config::ConfigError);
}

TEST(MonteCarlo, TheCriterionBoundsTheStatisticNotEachDraw) {
  const TestCase c = monte_carlo_case("mc", 20, 100);
  std::vector<CaseOutcome> draws;
  for (int j = 0; j < 20; ++j) draws.push_back(draw_outcome(j == 7 ? 0.09 : 0.01 + 0.001 * j));
  const CaseOutcome o = fold_draws(c, draws);
  // One draw in twenty beyond the bound: the p95 is the 19th value, within it.
  EXPECT_EQ(o.verdict, Verdict::kPass);
  ASSERT_EQ(o.criteria.size(), 1u);
  EXPECT_EQ(o.criteria[0].over_draws, "p95");
  EXPECT_DOUBLE_EQ(o.criteria[0].value, 0.01 + 0.001 * 19);
  ASSERT_EQ(o.criteria[0].draw_values.size(), 20u);
  EXPECT_DOUBLE_EQ(o.criteria[0].draw_values[7], 0.09);
  ASSERT_EQ(o.draws.size(), 20u);
  EXPECT_EQ(o.draws[7].verdict, Verdict::kFail);
  EXPECT_EQ(o.draws[7].plant_seed, 107);
  EXPECT_EQ(o.draws[7].folder, "draw-07");
  EXPECT_EQ(o.monte_carlo_draws, 20);
  EXPECT_DOUBLE_EQ(o.wall_s, 30.0);
  EXPECT_TRUE(o.metrics.empty());

  // Two draws beyond it: the p95 is beyond too.
  draws[3] = draw_outcome(0.08);
  const CaseOutcome failed = fold_draws(c, draws);
  EXPECT_EQ(failed.verdict, Verdict::kFail);
  EXPECT_DOUBLE_EQ(failed.criteria[0].value, 0.08);
}

// Each draw's comparison names its own draw of the other case; folded, they are one criterion
// against the other case, its statistic over every draw's ratio.
TEST(MonteCarlo, DrawByDrawComparisonsFoldIntoOneCriterion) {
  const TestCase c = monte_carlo_case("workspace", 3, 0);
  std::vector<CaseOutcome> draws;
  for (int j = 0; j < 3; ++j) {
    CaseOutcome d = draw_outcome(0.01);
    CriterionResult ratio = result(0.1 * (j + 1), 0.2);
    ratio.bound = "max_ratio";
    ratio.against = "joint/" + draw_folder(j, 3);
    ratio.own_value = 0.01;
    ratio.other_value = 0.01 / ratio.value;
    d.criteria.push_back(ratio);
    draws.push_back(d);
  }
  const CaseOutcome o = fold_draws(c, draws);
  ASSERT_EQ(o.criteria.size(), 2u);
  const CriterionResult& r = o.criteria[1];
  EXPECT_EQ(r.against, "joint");
  EXPECT_EQ(r.over_draws, "p95");
  ASSERT_EQ(r.draw_values.size(), 3u);
  EXPECT_DOUBLE_EQ(r.draw_values[2], 0.3);
  EXPECT_DOUBLE_EQ(r.value, 0.3);  // p95 of 3: the largest
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(o.verdict, Verdict::kFail);
}

TEST(MonteCarlo, ADrawThatCouldNotRunMakesTheCaseAnError) {
  const TestCase c = monte_carlo_case("mc", 3, 0);
  std::vector<CaseOutcome> draws = {draw_outcome(0.01), draw_outcome(0.01), CaseOutcome{}};
  draws[2].verdict = Verdict::kError;
  draws[2].error = "zenith-plant exited with status 1";
  const CaseOutcome o = fold_draws(c, draws);
  EXPECT_EQ(o.verdict, Verdict::kError);
  EXPECT_NE(o.error.find("draw 2 (plant seed 2): zenith-plant exited"), std::string::npos)
      << o.error;
  // Its missing value leaves the statistic undefined, never a pass on fewer draws.
  ASSERT_EQ(o.criteria.size(), 1u);
  EXPECT_TRUE(std::isnan(o.criteria[0].value));
  EXPECT_FALSE(o.criteria[0].passed);
}

TEST(MonteCarlo, ASmokeRunSaysHowManyDrawsRan) {
  const TestCase c = monte_carlo_case("mc", 20, 0);
  const CaseOutcome o = fold_draws(c, {draw_outcome(0.01), draw_outcome(0.02)});
  EXPECT_EQ(o.verdict, Verdict::kPass);
  bool said = false;
  for (const auto& n : o.notes)
    said = said || n.find("smoke run: 2 of the case's 20") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(MonteCarlo, FoldingACampaignKeepsTheCasesOrder) {
  TestCase plain;
  plain.name = "plain";
  const std::vector<TestCase> cases = {monte_carlo_case("mc", 2, 0), plain};
  const ExpandedCampaign x = expand_draws(cases);
  std::vector<CaseOutcome> runs = {draw_outcome(0.01), draw_outcome(0.2), draw_outcome(0.03)};
  runs[2].name = "plain";
  const std::vector<CaseOutcome> folded = fold_campaign(cases, x, runs);
  ASSERT_EQ(folded.size(), 2u);
  EXPECT_EQ(folded[0].name, "mc");
  EXPECT_EQ(folded[0].verdict, Verdict::kFail);  // p95 of 2 is the worse
  EXPECT_DOUBLE_EQ(folded[0].criteria[0].value, 0.2);
  EXPECT_EQ(folded[1].name, "plain");
  EXPECT_EQ(folded[1].verdict, Verdict::kPass);
}

}  // namespace
}  // namespace zenith::bench
