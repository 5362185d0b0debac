#include "bench/run/case_commands.hpp"

#include <gtest/gtest.h>

namespace zenith::bench {
namespace {

constexpr std::int64_t kS = 1'000'000'000;

TEST(CaseCommands, AStepIsTwoPointToCommands) {
  TestCase c;
  c.start_s = 1.0;
  c.duration_s = 10.0;
  c.trajectory = StepTrajectory{{10, 60}, {20, 50}, 3.0};
  const auto cmds = commands_for(c);
  ASSERT_EQ(cmds.size(), 2u);
  EXPECT_EQ(cmds[0].kind, zenith_acu_kCommandPointTo);
  EXPECT_EQ(cmds[0].at_ns, 1 * kS);
  EXPECT_EQ(cmds[1].at_ns, 4 * kS);
  EXPECT_DOUBLE_EQ(cmds[1].az_deg, 20.0);
}

TEST(CaseCommands, APassIsOneProgramTrackAboveTheMinimumElevation) {
  TestCase c;
  c.start_s = 1.0;
  c.duration_s = 600.0;
  PassTrajectory p;
  p.max_elevation_deg = 60.0;
  p.culmination_s = 300.0;
  c.trajectory = p;
  const auto cmds = commands_for(c);
  ASSERT_EQ(cmds.size(), 1u);
  EXPECT_EQ(cmds[0].kind, zenith_acu_kCommandProgramTrack);
  ASSERT_GE(cmds[0].points.size(), 2u);
  for (const auto& pt : cmds[0].points) EXPECT_GE(pt.el_deg, kMinTableElevationDeg);
}

TEST(CaseCommands, ARestartResendsTheCommandInEffectThenTheRest) {
  std::vector<Command> cmds{{zenith_acu_kCommandPointTo, 1 * kS, 1, 50, {}},
                            {zenith_acu_kCommandPointTo, 5 * kS, 2, 50, {}},
                            {zenith_acu_kCommandPointTo, 9 * kS, 3, 50, {}}};
  const auto after = commands_after_restart(cmds, 6 * kS, 7 * kS);
  ASSERT_EQ(after.size(), 2u);
  EXPECT_DOUBLE_EQ(after[0].az_deg, 2.0);
  EXPECT_EQ(after[0].at_ns, 7 * kS);
  EXPECT_DOUBLE_EQ(after[1].az_deg, 3.0);
  EXPECT_EQ(after[1].at_ns, 9 * kS);
  EXPECT_EQ(commands_after_restart(cmds, 0, 1 * kS).size(), 3u);  // none in effect yet
}

}  // namespace
}  // namespace zenith::bench
