// control: the control law's mode, geometry, site alignment, limits, gains and timing.
#include <fmt/format.h>

#include "controller/config/acu_sections.hpp"

namespace zenith::ctl::acu_yaml {
namespace {

constexpr Range kPositive = Range::above(0.0);
constexpr Range kNonNegative = Range::at_least(0.0);
constexpr Range kRate = Range::above(0.0, 360.0);    // deg/s
constexpr Range kAccel = Range::above(0.0, 3600.0);  // deg/s²

void read_geometry(const Fields& f, const Entry& section, MountGeometry& g) {
  f.read(section, {f.number("hinge_radius_m", g.hinge_radius_m, kPositive),
                   f.number("link_length_m", g.link_length_m, kPositive),
                   f.number("platform_separation_m", g.platform_separation_m, kPositive)});
}

void read_alignment(const Fields& f, const Entry& section, MountAlignment& a) {
  // A levelling error is small; tens of degrees is a unit mistake.
  constexpr Range kTilt = Range::at_least(-10.0, 10.0);
  f.read(section, {f.degrees("heading_deg", a.heading_rad, Range::at_least(-360.0, 360.0)),
                   f.degrees("tilt_about_x_deg", a.tilt_about_x_rad, kTilt),
                   f.degrees("tilt_about_y_deg", a.tilt_about_y_rad, kTilt)});
}

void read_joints(const Fields& f, const Entry& section, JointLimits& j) {
  constexpr Range kAngle = Range::at_least(-180.0, 180.0);
  const auto given = f.read(
      section, {f.degrees("min_deg", j.min_rad, kAngle), f.degrees("max_deg", j.max_rad, kAngle),
                f.degrees("max_rate_deg_s", j.max_rate_rad_s, kRate),
                f.degrees("max_accel_deg_s2", j.max_accel_rad_s2, kAccel)});
  if (!(j.min_rad < j.max_rad)) {
    f.reader().fail(loc_of(given, {"max_deg", "min_deg"}, section.loc),
                    fmt::format("min_deg ({:.6g}) must be below max_deg ({:.6g})",
                                rad_to_deg(j.min_rad), rad_to_deg(j.max_rad)));
  }
}

void read_trajectory(const Fields& f, const Entry& section, TrajectoryLimits& t) {
  f.read(section, {f.degrees("max_rate_deg_s", t.max_rate_rad_s, kRate),
                   f.degrees("max_accel_deg_s2", t.max_accel_rad_s2, kAccel)});
}

void read_gains(const Fields& f, const Entry& section, LoopGains& g) {
  f.read(
      section,
      {// kp >= 1 is unstable with the loop's delay (ctl::validate).
       f.number("kp", g.kp, Range::half_open(0.0, 1.0)), f.number("ki_1_s", g.ki_1_s, kNonNegative),
       f.degrees("rest_deadzone_deg", g.rest_deadzone_rad, Range::at_least(0.0, 10.0)),
       f.degrees("deadzone_fade_rate_deg_s", g.deadzone_fade_rate_rad_s, kRate),
       f.number("rest_filter_s", g.rest_filter_s, Range::at_least(0.0, 60.0)),
       f.degrees("integrator_limit_deg", g.integrator_limit_rad, Range::above(0.0, 180.0)),
       f.number("integrator_leak_1_s", g.integrator_leak_1_s, kNonNegative),
       f.number("velocity_feedforward_s", g.velocity_feedforward_s, kNonNegative),
       f.number("accel_feedforward_s2", g.accel_feedforward_s2, kNonNegative)});
}

void read_stow(const Fields& f, const Entry& section, Pointing& p) {
  f.read(section, {f.degrees("az_deg", p.az_rad, Range::half_open(0.0, 360.0)),
                   f.degrees("el_deg", p.el_rad, Range::at_least(0.0, 90.0))});
}

void read_workspace(const Fields& f, const Entry& section, WorkspaceLimits& w) {
  constexpr Range kFraction = Range::at_least(0.0, 1.0);
  f.read(section, {f.degrees("min_elevation_deg", w.min_elevation_rad, Range::at_least(0.0, 90.0)),
                   f.number("min_leg_transmission", w.min_leg_transmission, kFraction),
                   f.number("min_middle_radius_m", w.min_middle_radius_m, kNonNegative),
                   f.number("max_condition", w.max_condition, Range::at_least(1.0)),
                   f.number("min_forward_rcond", w.min_forward_rcond, kFraction)});
}

}  // namespace

void read_control(const Fields& f, const Entry& section, ControlConfig& c, ControlMode& mode) {
  const YamlReader& r = f.reader();
  f.read(
      section,
      {Fields::custom("mode",
                      [&](const Entry& e) {
                        mode = r.choice(e.value, e.loc, {"joint", "workspace"}) == "joint"
                                   ? ControlMode::kJoint
                                   : ControlMode::kWorkspace;
                      }),
       f.section("geometry", read_geometry, c.geometry),
       f.section("alignment", read_alignment, c.alignment),
       f.section("joints", read_joints, c.joints), f.section("slew", read_trajectory, c.slew),
       f.section("track", read_trajectory, c.track), f.section("gains", read_gains, c.gains),
       f.section("stow", read_stow, c.stow_mount),
       f.section("workspace", read_workspace, c.workspace),
       f.ms_as_ns("target_lead_ms", c.target_lead_ns, Range::at_least(0.0, kMaxDurationMs)),
       f.ms_as_ns("beta_latency_ms", c.beta_latency_ns, Range::at_least(0.0, kMaxDurationMs)),
       f.ms_as_ns("max_beta_age_ms", c.max_beta_age_ns, Range::above(0.0, kMaxDurationMs)),
       f.degrees("max_plausible_error_deg", c.max_plausible_error_rad, Range::above(0.0, 180.0)),
       f.number("mode_transfer_time_s", c.mode_transfer_time_s, Range::above(0.0, kMaxDurationS)),
       f.integer("max_track_points", c.max_track_points, 2, 10'000'000)});
}

}  // namespace zenith::ctl::acu_yaml
