// parse_tolerance: the command-line form of Tolerances.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>

#include "bench/replay/compare.hpp"

namespace zenith::bench::replay {
namespace {

using ::testing::HasSubstr;

TEST(ParseTolerance, EachKeyOnTopOfTheBase) {
  Tolerances base;
  base.target_pu = 9;
  const Tolerances t = parse_tolerance("sync_ns=100000", base);
  EXPECT_EQ(t.sync_period_ns, 100'000);
  EXPECT_EQ(t.target_pu, 9);  // kept
  EXPECT_EQ(parse_tolerance("target_pu=5").target_pu, 5);
  EXPECT_EQ(parse_tolerance("controlword_mask=0x027F").controlword_mask, 0x027F);
  EXPECT_EQ(parse_tolerance("controlword_mask=0XFFFF").controlword_mask, 0xFFFF);
  EXPECT_EQ(parse_tolerance("controlword_mask=639").controlword_mask, 0x027F);
  EXPECT_EQ(parse_tolerance("cycles=0").cycle_count_slack, 0u);
  EXPECT_EQ(parse_tolerance("drive2.target_pu=40").drive_target_pu[1], 40);
  EXPECT_EQ(parse_tolerance("drive3.controlword_mask=0x000F").drive_controlword_mask[2], 0x000F);
  EXPECT_EQ(parse_tolerance("target_pu=2147483647").target_pu, 2147483647);
}

TEST(ParseTolerance, SeveralItemsSeparatedByCommas) {
  const Tolerances t = parse_tolerance(" target_pu = 5 , sync_ns=0x10,drive1.target_pu=0 ");
  EXPECT_EQ(t.target_pu, 5);
  EXPECT_EQ(t.sync_period_ns, 16);
  EXPECT_EQ(t.drive_target_pu[0], 0);
  EXPECT_EQ(t.target_pu_of(1), 0);
  EXPECT_EQ(t.target_pu_of(2), 5);
}

std::string error_of(std::string_view spec) {
  try {
    parse_tolerance(spec);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for '" << spec << "'";
  return {};
}

TEST(ParseTolerance, BadInputIsAClearError) {
  EXPECT_EQ(error_of("target_pu=-5"),
            "tolerance 'target_pu=-5': '-5' is not a non-negative integer (decimal, or hex with "
            "0x)");
  EXPECT_EQ(error_of("target_pu"), "tolerance 'target_pu': expected key=value, e.g. target_pu=5");
  EXPECT_EQ(error_of("target_pu="), "tolerance 'target_pu=': no value after 'target_pu='");
  EXPECT_EQ(error_of("=5"), "tolerance '=5': no key before '='");
  EXPECT_EQ(error_of("controlword_mask=0x1FFFF"),
            "tolerance 'controlword_mask=0x1FFFF': 0x1FFFF is above the largest allowed, 65535");
  EXPECT_EQ(error_of("target_pu=2147483648"),
            "tolerance 'target_pu=2147483648': 2147483648 is above the largest allowed, "
            "2147483647");
  EXPECT_THAT(error_of("sync_ns=99999999999999999999999"), HasSubstr("above the largest"));
  EXPECT_THAT(error_of("target_pu=5pu"), HasSubstr("'5pu' is not a non-negative integer"));
  EXPECT_THAT(error_of("target_pu=0x"), HasSubstr("'0x' is not a non-negative integer"));
  EXPECT_THAT(error_of("target_pu=+5"), HasSubstr("'+5' is not a non-negative integer"));
  EXPECT_THAT(error_of("target=5"),
              HasSubstr("tolerance 'target=5': unknown key 'target' (known: target_pu, "));
  EXPECT_THAT(error_of("drive4.target_pu=1"), HasSubstr("'drive4': drives are drive1..drive3"));
  EXPECT_THAT(error_of("drive0.target_pu=1"), HasSubstr("drives are drive1..drive3"));
  EXPECT_THAT(error_of("drive1.sync_ns=1"), HasSubstr("unknown key 'drive1.sync_ns'"));
  EXPECT_THAT(error_of("target_pu=1,,sync_ns=2"), HasSubstr("an empty item between commas"));
  EXPECT_THAT(error_of("target_pu=1,"), HasSubstr("an empty item between commas"));
  EXPECT_THAT(error_of(""), HasSubstr("empty tolerance"));
  EXPECT_THAT(error_of("  "), HasSubstr("empty tolerance"));
}

}  // namespace
}  // namespace zenith::bench::replay
