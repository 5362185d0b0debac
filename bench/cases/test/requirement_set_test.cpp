// The requirements file is read as its readers see it: the rows of its Markdown tables whose
// first cell is an ID. The validator checks each criterion's `req` against it.
#include "bench/cases/requirement_set.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "bench/cases/case_loader.hpp"
#include "bench/cases/test/case_files.hpp"

namespace zenith::bench {
namespace {

using ::testing::HasSubstr;

constexpr const char* kRequirements = R"(# Requirements

Prose with a | pipe that is not a table.

| ID | requirement | bound | source or rationale |
|---|---|---|---|
| PNT-1 | The beam stays on the target | max ≤ 0.146° | 0.1 θ3dB |
| TIM-1 | SYNC every 10 ms | jitter p99 ≤ 1000 µs \| or less | the drives interpolate |
)";

using test::load_error;

std::string parse_error(const std::string& text) {
  try {
    parse_requirements(text, "req.md");
  } catch (const RequirementError& e) {
    return e.what();
  }
  return "no error";
}

TEST(RequirementSet, ReadsTheRowsOfTheTables) {
  const RequirementSet set = parse_requirements(kRequirements, "req.md");
  ASSERT_EQ(set.all().size(), 2u);
  EXPECT_EQ(set.all()[0].id, "PNT-1");
  EXPECT_EQ(set.all()[0].statement, "The beam stays on the target");
  EXPECT_EQ(set.all()[0].bound, "max ≤ 0.146°");
  EXPECT_EQ(set.all()[0].line, 7);
  EXPECT_EQ(set.all()[1].bound, "jitter p99 ≤ 1000 µs | or less");  // an escaped pipe
  EXPECT_NE(set.find("TIM-1"), nullptr);
  EXPECT_EQ(set.find("TIM-2"), nullptr);
  EXPECT_EQ(set.source(), "req.md");
}

TEST(RequirementSet, IdsHaveOneForm) {
  for (const char* id : {"PNT-1", "TIM-12", "SA-3", "ABCD-0"}) EXPECT_TRUE(is_requirement_id(id));
  for (const char* id : {"ID", "pnt-1", "P-1", "ABCDE-1", "PNT-", "PNT1", "PNT-1a", ""}) {
    EXPECT_FALSE(is_requirement_id(id)) << id;
  }
}

TEST(RequirementSet, BadRowsSayWhereAndWhat) {
  EXPECT_THAT(parse_error("| PNT-1 | statement | bound | why |\n| PNT-1 | again | b | w |\n"),
              HasSubstr("req.md:2: requirement PNT-1 repeated (first at line 1)"));
  EXPECT_THAT(parse_error("text\n| TIM-1 | only two |\n"),
              HasSubstr("req.md:2: requirement TIM-1: expected | ID | requirement | bound | "
                        "rationale |, got 2 cells"));
  EXPECT_THAT(parse_error("| TIM-1 |  | bound | why |\n"),
              HasSubstr("req.md:1: requirement TIM-1: empty statement"));
  EXPECT_THAT(parse_error("# no table\n"), HasSubstr("req.md: no requirement rows"));
  EXPECT_THAT(
      [] {
        try {
          load_requirements("/nonexistent/requirements.md");
        } catch (const RequirementError& e) {
          return std::string(e.what());
        }
        return std::string("no error");
      }(),
      HasSubstr("/nonexistent/requirements.md: cannot read the requirements"));
}

TEST(RequirementSet, CriteriaNameKnownRequirements) {
  const RequirementSet set = parse_requirements(kRequirements, "req.md");
  const auto dir = test::test_dir();
  const auto path = test::write_file(dir / "case.yaml", R"(name: a-case
description: "A case"
duration_s: 20
trajectory: {kind: hold}
criteria:
  - {metric: pointing_error_max_deg, max: 0.1, req: PNT-1}
  - {metric: telemetry_lost, max: 0, req: TEL-9}
  - {metric: fault_latches, max: 0}
)");
  const TestCase tc = load_case(path);
  EXPECT_EQ(tc.criteria[0].req, "PNT-1");
  auto errors = check_requirements(tc, set, false);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_THAT(errors[0], HasSubstr("case.yaml:7: criterion on telemetry_lost: req TEL-9 is not "
                                   "in req.md"));
  errors = check_requirements(tc, set, true);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_THAT(errors[1], HasSubstr("case.yaml:8: criterion on fault_latches: no req"));
}

TEST(RequirementSet, AReqMustLookLikeAnId) {
  const auto dir = test::test_dir();
  const auto path = test::write_file(dir / "case.yaml", R"(name: a-case
description: "A case"
duration_s: 20
trajectory: {kind: hold}
criteria:
  - {metric: telemetry_lost, max: 0, req: telemetry}
)");
  const std::string error = load_error(path);
  EXPECT_THAT(error, HasSubstr("case.yaml:6"));
  EXPECT_THAT(error, HasSubstr("a requirement ID like PNT-2"));
}

TEST(CaseLoader, ExpectedFailureNeedsItsReason) {
  const auto dir = test::test_dir();
  const auto ok = test::write_file(dir / "xfail.yaml", R"(name: a-case
description: "A case"
duration_s: 20
xfail: "0.09 deg RMS measured against PNT-1's 0.05"
trajectory: {kind: hold}
)");
  const TestCase tc = load_case(ok);
  ASSERT_TRUE(tc.xfail.has_value());
  EXPECT_EQ(*tc.xfail, "0.09 deg RMS measured against PNT-1's 0.05");
  EXPECT_EQ(tc.xfail_line, 4);
  const auto empty = test::write_file(dir / "empty.yaml", R"(name: a-case
description: "A case"
duration_s: 20
xfail: ""
trajectory: {kind: hold}
)");
  const std::string error = load_error(empty);
  EXPECT_THAT(error, HasSubstr("empty.yaml:4"));
  EXPECT_THAT(error, HasSubstr("the reason, with the measured figure"));
}

}  // namespace
}  // namespace zenith::bench
