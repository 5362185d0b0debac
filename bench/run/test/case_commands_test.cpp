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

// The whole pass goes out, below the horizon too: what the mount cannot reach is the
// controller's to leave out or refuse, not the bench's to hide.
TEST(CaseCommands, APassIsOneProgramTrackOfTheWholePass) {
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
  ASSERT_EQ(cmds[0].points.size(), 1199u);  // every 0.5 s from 1 s to 600 s
  EXPECT_EQ(cmds[0].points.front().t_ns, 1 * kS);
  EXPECT_EQ(cmds[0].points.back().t_ns, 600 * kS);
  EXPECT_LT(cmds[0].points.front().el_deg, 5.0);  // 300 s before culmination: near the horizon
  EXPECT_NEAR(cmds[0].points[600].el_deg, 60.0, 1e-6);  // culmination at τ = 300 s
}

TEST(CaseCommands, AnEphemerisGoesOutRowForRow) {
  TestCase c;
  c.start_s = 0.0;
  c.duration_s = 20.0;
  EphemerisTrajectory e;
  e.points = {{2.0, 250.0, 3.0}, {3.0, 250.5, 9.9}, {4.0, 251.0, 12.0}};
  c.trajectory = e;
  const auto cmds = commands_for(c);
  ASSERT_EQ(cmds.size(), 1u);
  ASSERT_EQ(cmds[0].points.size(), 3u);
  EXPECT_EQ(cmds[0].at_ns, 2 * kS);  // from the first row, when the controller is up
  EXPECT_DOUBLE_EQ(cmds[0].points[0].el_deg, 3.0);
  EXPECT_DOUBLE_EQ(cmds[0].points[1].az_deg, 250.5);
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

// The tracking mode goes out among the pointing commands in time order, and a restart sends the
// pointing and the tracking mode in effect again, both: the restarted controller has neither.
TEST(CaseCommands, TheTrackingModeGoesOutInOrderAndAgainAfterARestart) {
  TestCase c;
  c.start_s = 1.0;
  c.duration_s = 10.0;
  c.trajectory = StepTrajectory{{10, 60}, {20, 50}, 6.0};
  c.tracking = CaseTracking{"step", 3.0, 0.0, 1};
  const auto cmds = commands_for(c);
  ASSERT_EQ(cmds.size(), 3u);
  EXPECT_EQ(cmds[1].kind, zenith_acu_kCommandTrackingMode);
  EXPECT_EQ(cmds[1].mode, zenith_acu_kTrackingStep);
  EXPECT_EQ(cmds[1].at_ns, 3 * kS);
  EXPECT_EQ(cmds[2].at_ns, 7 * kS);
  const auto after = commands_after_restart(cmds, 5 * kS, 6 * kS);
  ASSERT_EQ(after.size(), 3u);
  EXPECT_EQ(after[0].kind, zenith_acu_kCommandPointTo);
  EXPECT_EQ(after[0].at_ns, 6 * kS);
  EXPECT_EQ(after[1].kind, zenith_acu_kCommandTrackingMode);
  EXPECT_EQ(after[1].at_ns, 6 * kS);
  EXPECT_EQ(after[2].at_ns, 7 * kS);
}

}  // namespace
}  // namespace zenith::bench
