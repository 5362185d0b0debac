// Every rejection reason of validate_command, table-driven: each case names the field it must
// blame.
#include "controller/control/command_validation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace zenith::ctl {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

SitePointing site(double az_deg, double el_deg) { return {deg_to_rad(az_deg), deg_to_rad(el_deg)}; }

// A slow, valid track: el 40° → 50° at az 100° over 20 s.
ProgramTrackCommand good_track(std::int64_t t0 = 10 * kSecond) {
  ProgramTrackCommand c;
  for (int i = 0; i <= 20; ++i) c.points.push_back({t0 + i * kSecond, site(100.0, 40.0 + 0.5 * i)});
  return c;
}

ProgramTrackCommand with_point(ProgramTrackCommand c, std::size_t i, TrackPoint p) {
  c.points[i] = p;
  return c;
}

struct Case {
  const char* name;
  Command command;
  AcuState state = AcuState::kOperational;
  const char* expected;  ///< nullptr: accepted; else a substring of the reason
  void (*configure)(ControlConfig&) = nullptr;
  double current_el_deg = 80.0;  ///< where the antenna is commanded now (mount az 0)
};

// size: table
std::vector<Case> cases() {
  const ProgramTrackCommand track = good_track();
  std::vector<Case> out = {
      {"hold", HoldCommand{}, AcuState::kOperational, nullptr},
      {"point-to", PointToCommand{site(10.0, 45.0)}, AcuState::kOperational, nullptr},
      {"stow", StowCommand{}, AcuState::kOperational, nullptr},
      {"track", track, AcuState::kOperational, nullptr},
      {"mode while disabled", ModeCommand{ControlMode::kJoint}, AcuState::kDisabled, nullptr},
      // State table.
      {"hold in fault", HoldCommand{}, AcuState::kFault,
       "state: hold is not accepted in state fault"},
      {"point-to while disabled", PointToCommand{site(10.0, 45.0)}, AcuState::kDisabled,
       "state: point-to is not accepted in state disabled"},
      {"track while initialising", track, AcuState::kInitialising,
       "state: program track is not accepted in state initialising"},
      {"stow in fault", StowCommand{}, AcuState::kFault, "state: stow is not accepted"},
      {"mode in fault", ModeCommand{}, AcuState::kFault,
       "state: mode is not accepted in state fault"},
      {"mode unknown", ModeCommand{static_cast<ControlMode>(7)}, AcuState::kOperational,
       "mode: unknown value 7"},
      // Fields.
      {"point-to nan az", PointToCommand{{kNan, 0.5}}, AcuState::kOperational,
       "target.az_rad: not finite"},
      {"point-to inf el", PointToCommand{{0.5, kInf}}, AcuState::kOperational,
       "target.el_rad: not finite"},
      {"point-to el above 90", PointToCommand{site(0.0, 91.0)}, AcuState::kOperational,
       "target.el_rad: 91.0000 deg is outside [-90, 90] deg"},
      {"point-to below the workspace", PointToCommand{site(0.0, 5.0)}, AcuState::kOperational,
       "target: mount elevation 5.00 deg is below the workspace limit 10.00 deg"},
      {"track point nan el", with_point(track, 4, {14 * kSecond, {0.5, kNan}}),
       AcuState::kOperational, "points[4].el_rad: not finite"},
      {"track point inf az", with_point(track, 0, {10 * kSecond, {-kInf, 0.5}}),
       AcuState::kOperational, "points[0].az_rad: not finite"},
      {"track time repeated", with_point(track, 3, {12 * kSecond, site(100.0, 41.5)}),
       AcuState::kOperational,
       "points[3].t_ns: 12000000000 is not after points[2].t_ns 12000000000"},
      {"track time backwards", with_point(track, 7, {5 * kSecond, site(100.0, 43.5)}),
       AcuState::kOperational, "points[7].t_ns: 5000000000 is not after points[6].t_ns"},
      {"track too short", ProgramTrackCommand{{{kSecond, site(0.0, 45.0)}}}, AcuState::kOperational,
       "points: 1 given, a program track needs at least 2"},
      {"track point below the workspace", with_point(track, 12, {22 * kSecond, site(100.0, 8.0)}),
       AcuState::kOperational, "points[12]: mount elevation 8.00 deg is below the workspace limit"},
      {"track already over", good_track(-100 * kSecond), AcuState::kOperational,
       "points[20].t_ns: the table ends at -80000000000, before now (0)"},
  };
  // Dynamics: a table that jumps 3° in one second needs 3°/s, more than the track limit of 2°/s.
  ProgramTrackCommand fast = track;
  for (std::size_t i = 10; i < fast.points.size(); ++i)
    fast.points[i].site.el_rad += deg_to_rad(3.0);
  out.push_back({"track too fast", fast, AcuState::kOperational, "needs a pointing rate of",
                 [](ControlConfig& c) {
                   c.track.max_rate_rad_s = deg_to_rad(2.0);
                   c.track.max_accel_rad_s2 = 1e3;
                 }});
  out.push_back({"track needs too much acceleration", fast, AcuState::kOperational,
                 "needs a pointing acceleration of", [](ControlConfig& c) {
                   c.track.max_rate_rad_s = 1e3;
                   c.track.max_accel_rad_s2 = deg_to_rad(1.0);
                 }});
  out.push_back({"track needs too much joint rate", track, AcuState::kOperational,
                 "points[0]..[1]: needs joint",
                 [](ControlConfig& c) { c.joints.max_rate_rad_s = deg_to_rad(0.05); }});
  out.push_back({"track needs too much joint acceleration", fast, AcuState::kOperational,
                 "above joints.max_accel", [](ControlConfig& c) {
                   c.track.max_accel_rad_s2 = 1e3;
                   c.joints.max_accel_rad_s2 = deg_to_rad(0.5);
                 }});
  out.push_back({"track too long", track, AcuState::kOperational, "points: 21 given, at most 20",
                 [](ControlConfig& c) { c.max_track_points = 20; }});
  // Between the points: a short steep segment after a long flat one makes the spline dip by
  // about 2° in the middle of the flat one, below the limit, though every point is above it.
  const ProgramTrackCommand dipping{{{0, site(100.0, 10.2)},
                                     {kSecond, site(100.0, 10.2)},
                                     {kSecond + kSecond / 10, site(100.0, 11.2)}}};
  out.push_back({"track dips below the workspace between points", dipping, AcuState::kOperational,
                 "points[0]..[1] (interpolated): mount elevation 7.", [](ControlConfig& c) {
                   c.track.max_rate_rad_s = 1e3;
                   c.track.max_accel_rad_s2 = 1e3;
                 }});
  // ... and with a wild enough table the spline leaves the sphere's reachable part altogether.
  const ProgramTrackCommand wild{{{0, site(100.0, 11.0)},
                                  {kSecond, site(100.0, 11.0)},
                                  {kSecond + kSecond / 1000, site(100.0, 80.0)}}};
  out.push_back({"track leaves the reachable workspace", wild, AcuState::kOperational,
                 "points[0]..[1]: the interpolated track leaves the reachable workspace",
                 [](ControlConfig& c) {
                   c.track.max_rate_rad_s = 1e9;
                   c.track.max_accel_rad_s2 = 1e9;
                 }});
  // Geometry beyond elevation: a pose the IK refuses (here through a tightened margin).
  out.push_back({"point-to ill-conditioned", PointToCommand{site(10.0, 20.0)},
                 AcuState::kOperational, "target: mount az 350.00 el 20.00 deg: solve_ik: ill",
                 [](ControlConfig& c) { c.workspace.max_condition = 4.0; }});
  out.push_back({"track point outside the joint limits", track, AcuState::kOperational,
                 "points[0]: joint",
                 [](ControlConfig& c) { c.joints.max_rad = deg_to_rad(40.0); }});
  // The path matters, not only the ends. The default workspace is convex along great circles
  // (every margin improves towards zenith), so a path fails only where it starts outside, e.g.
  // from mount el 5° after a manual move.
  out.push_back({"point-to path from outside", PointToCommand{site(270.0, 11.0)},
                 AcuState::kOperational, "path at 1%: mount elevation 5.19 deg", nullptr, 5.0});
  out.push_back({"stow path from outside", StowCommand{}, AcuState::kOperational,
                 "stow path at 1%: mount elevation", nullptr, 5.0});
  out.push_back({"acquisition path from outside", track, AcuState::kOperational,
                 "acquisition path at", nullptr, 5.0});
  return out;
}

TEST(CommandValidation, EveryReason) {
  for (const Case& c : cases()) {
    ControlConfig config;
    if (c.configure != nullptr) c.configure(config);
    ValidationContext context{&config, c.state, 0,
                              boresight_from_pointing({0.0, deg_to_rad(c.current_el_deg)})};
    const ValidationResult r = validate_command(c.command, context);
    if (c.expected == nullptr) {
      EXPECT_TRUE(r.accepted) << c.name << ": " << r.reason;
      EXPECT_TRUE(r.reason.empty()) << c.name;
    } else {
      EXPECT_FALSE(r.accepted) << c.name;
      EXPECT_NE(r.reason.find(c.expected), std::string::npos)
          << c.name << ": got \"" << r.reason << "\", expected \"" << c.expected << "\"";
    }
  }
}

// A pass from a tracking program starts and ends below the mount's reach: those rows are left
// out, the acceptance names them, and the track is the reachable middle.
TEST(CommandValidation, TrackRowsOutOfReachAtTheEndsAreLeftOut) {
  ControlConfig config;
  const ValidationContext context{&config, AcuState::kOperational, 0,
                                  boresight_from_pointing({0.0, deg_to_rad(80.0)})};
  ProgramTrackCommand pass;
  const double el_deg[] = {2.0, 6.0, 11.0, 14.0, 17.0, 20.0, 16.0, 12.0, 8.0};
  for (int i = 0; i < 9; ++i) {
    pass.points.push_back({(10 + 2 * i) * kSecond, site(100.0 + i, el_deg[i])});
  }
  const ValidationResult r = validate_command(pass, context);
  ASSERT_TRUE(r.accepted) << r.reason;
  EXPECT_EQ(r.first_point, 2u);
  EXPECT_EQ(r.end_point, 8u);
  EXPECT_EQ(r.note.rfind("left out, out of reach: points[0..1] and points[8] (points[0]: mount "
                         "elevation 2.00 deg is below the workspace limit 10.00 deg)",
                         0),
            0u)
      << r.note;
  EXPECT_LE(r.note.size(), 159u);  // fits the acknowledgement
  // Only the start out of reach.
  pass.points.pop_back();
  const ValidationResult start_only = validate_command(pass, context);
  ASSERT_TRUE(start_only.accepted) << start_only.reason;
  EXPECT_EQ(start_only.end_point, 8u);
  EXPECT_NE(start_only.note.find("points[0..1] ("), std::string::npos) << start_only.note;
  // A table within reach keeps every row and says nothing.
  const ValidationResult whole = validate_command(good_track(), context);
  ASSERT_TRUE(whole.accepted);
  EXPECT_EQ(whole.first_point, 0u);
  EXPECT_EQ(whole.end_point, 21u);
  EXPECT_TRUE(whole.note.empty());
  // One reachable row is no track.
  ProgramTrackCommand one{{{10 * kSecond, site(0.0, 5.0)}, {11 * kSecond, site(0.0, 30.0)}}};
  EXPECT_EQ(validate_command(one, context).reason,
            "points: only points[1] of 2 rows is within the workspace");
}

TEST(CommandValidation, StateTable) {
  const Command motion[] = {HoldCommand{}, PointToCommand{}, StowCommand{}, ProgramTrackCommand{}};
  for (const Command& c : motion) {
    EXPECT_TRUE(command_allowed_in_state(c, AcuState::kOperational)) << command_name(c);
    for (AcuState s : {AcuState::kInitialising, AcuState::kDisabled, AcuState::kFault}) {
      EXPECT_FALSE(command_allowed_in_state(c, s)) << command_name(c) << " " << to_string(s);
    }
  }
  EXPECT_TRUE(command_allowed_in_state(ModeCommand{}, AcuState::kDisabled));
  EXPECT_FALSE(command_allowed_in_state(ModeCommand{}, AcuState::kInitialising));
  EXPECT_FALSE(command_allowed_in_state(ModeCommand{}, static_cast<AcuState>(9)));
}

TEST(CommandValidation, NoConfig) {
  EXPECT_EQ(validate_command(HoldCommand{}, {}).reason, "context: no configuration");
}

TEST(ControlConfig, ValidateNamesTheField) {
  EXPECT_EQ(validate(ControlConfig{}), "");
  ControlConfig c;
  c.gains.ki_1_s = 60.0;
  EXPECT_NE(validate(c).find("gains.ki_1_s"), std::string::npos);
  c = {};
  c.joints.max_rate_rad_s = kNan;
  EXPECT_NE(validate(c).find("joints.max_rate_deg_s: expected a number in (0, 360], got nan"),
            std::string::npos);
  c = {};
  c.joints.min_rad = 1.0;
  c.joints.max_rad = 0.5;
  EXPECT_NE(validate(c).find("joints.min_rad"), std::string::npos);
  c = {};
  c.geometry.link_length_m = -1.0;
  EXPECT_NE(validate(c).find("geometry.link_length_m"), std::string::npos);
  c = {};
  c.gains.kp = 1.5;
  EXPECT_NE(validate(c).find("gains.kp"), std::string::npos);
}

}  // namespace
}  // namespace zenith::ctl
