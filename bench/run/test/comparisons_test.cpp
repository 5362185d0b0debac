#include "bench/run/comparisons.hpp"

#include <gtest/gtest.h>

namespace zenith::bench {
namespace {

TestCase with_comparison(double max_ratio) {
  TestCase c;
  c.name = "workspace";
  c.duration_s = 70;
  Comparison cmp;
  cmp.metric = "pointing_error_rms_deg";
  cmp.against = "joint";
  cmp.ratio = max_ratio;
  cmp.window = Window{20, 60};
  c.comparisons.push_back(cmp);
  return c;
}

CaseOutcome outcome(const char* name, double rms) {
  CaseOutcome o;
  o.name = name;
  o.verdict = Verdict::kPass;
  o.windows.push_back({Window{20, 60}, {{"pointing_error_rms_deg", rms}}});
  return o;
}

TEST(Comparisons, BothCasesGetTheComparisonsWindow) {
  TestCase joint;
  joint.name = "joint";
  joint.duration_s = 70;
  const auto w = comparison_windows({with_comparison(0.2), joint});
  ASSERT_EQ(w[0].size(), 1u);
  ASSERT_EQ(w[1].size(), 1u);
  EXPECT_EQ(w[1][0].from_s, 20);
  EXPECT_EQ(missing_references({with_comparison(0.2)}), std::vector<std::string>{"joint"});
}

TEST(Comparisons, TheRatioDecidesAndFailsAPassingCase) {
  TestCase joint;
  joint.name = "joint";
  const std::vector<TestCase> cases{with_comparison(0.2), joint};
  std::vector<CaseOutcome> good{outcome("workspace", 0.01), outcome("joint", 0.08)};
  apply_comparisons(cases, good);
  ASSERT_EQ(good[0].criteria.size(), 1u);
  EXPECT_NEAR(good[0].criteria[0].value, 0.125, 1e-12);
  EXPECT_TRUE(good[0].criteria[0].passed);
  EXPECT_EQ(good[0].verdict, Verdict::kPass);
  std::vector<CaseOutcome> bad{outcome("workspace", 0.03), outcome("joint", 0.08)};
  apply_comparisons(cases, bad);
  EXPECT_FALSE(bad[0].criteria[0].passed);
  EXPECT_EQ(bad[0].verdict, Verdict::kFail);
  EXPECT_EQ(bad[1].verdict, Verdict::kPass);  // the other case is not judged by it
}

TEST(Comparisons, AnOtherCaseWithoutTheMetricMakesItUnavailable) {
  TestCase joint;
  joint.name = "joint";
  std::vector<CaseOutcome> out{outcome("workspace", 0.01), CaseOutcome{}};
  out[1].name = "joint";
  apply_comparisons({with_comparison(0.2), joint}, out);
  EXPECT_FALSE(out[0].criteria[0].available);
  EXPECT_EQ(out[0].verdict, Verdict::kFail);
}

// A case skipped (it needs real time under --time virtual) has nothing to compare.
TEST(Comparisons, ASkippedCaseIsNotCompared) {
  TestCase joint;
  joint.name = "joint";
  std::vector<CaseOutcome> out{outcome("workspace", 0.01), outcome("joint", 0.08)};
  out[0].verdict = Verdict::kSkipped;
  apply_comparisons({with_comparison(0.2), joint}, out);
  EXPECT_TRUE(out[0].criteria.empty());
  EXPECT_EQ(out[0].verdict, Verdict::kSkipped);
}

}  // namespace
}  // namespace zenith::bench
