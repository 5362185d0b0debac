// The tables: one line per key of the control: section. A range here is the only one the key
// has; the docs table and the example file are generated from these lines.
#include "controller/control/control_params.hpp"

#include <array>

namespace zenith::ctl::params {
namespace {

constexpr Range kPositive = Range::above(0.0);
constexpr Range kNonNegative = Range::at_least(0.0);
constexpr Range kRate = Range::above(0.0, 360.0);    // deg/s
constexpr Range kAccel = Range::above(0.0, 3600.0);  // deg/s²
constexpr Range kFraction = Range::at_least(0.0, 1.0);
constexpr Range kJointAngle = Range::at_least(-180.0, 180.0);
// A levelling error is small; tens of degrees is a unit mistake.
constexpr Range kTilt = Range::at_least(-10.0, 10.0);

using G = MountGeometry;
const std::array<Param<G>, 3> kGeometry{{
    {"hinge_radius_m", Unit::kMetre, kPositive, "R, radius of both hinge circles",
     &G::hinge_radius_m},
    {"link_length_m", Unit::kMetre, kPositive, "L, all six links", &G::link_length_m},
    {"platform_separation_m", Unit::kMetre, kPositive, "H, held constant by the IK; H < 2L",
     &G::platform_separation_m},
}};

using A = MountAlignment;
const std::array<Param<A>, 3> kAlignment{{
    {"heading_deg", Unit::kDegree, Range::at_least(-360.0, 360.0),
     "site azimuth of the mount's +x axis", &A::heading_rad},
    {"tilt_about_x_deg", Unit::kDegree, kTilt, "levelling error about mount x",
     &A::tilt_about_x_rad},
    {"tilt_about_y_deg", Unit::kDegree, kTilt, "levelling error about mount y",
     &A::tilt_about_y_rad},
}};

using J = JointLimits;
const std::array<Param<J>, 4> kJoints{{
    {"min_deg", Unit::kDegree, kJointAngle, "lower-joint target limit; below max_deg", &J::min_rad},
    {"max_deg", Unit::kDegree, kJointAngle, "upper lower-joint target limit", &J::max_rad},
    {"max_rate_deg_s", Unit::kDegreePerS, kRate, "joint rate limit", &J::max_rate_rad_s},
    {"max_accel_deg_s2", Unit::kDegreePerS2, kAccel, "joint acceleration limit",
     &J::max_accel_rad_s2},
}};

using T = TrajectoryLimits;
const std::array<Param<T>, 2> kTrajectory{{
    {"max_rate_deg_s", Unit::kDegreePerS, kRate, "largest pointing rate of the profile",
     &T::max_rate_rad_s},
    {"max_accel_deg_s2", Unit::kDegreePerS2, kAccel, "largest pointing acceleration",
     &T::max_accel_rad_s2},
}};

using L = LoopGains;
const std::array<Param<L>, 9> kGains{{
    // kp >= 1 is unstable with the loop's delay.
    {"kp", Unit::kNone, Range::half_open(0.0, 1.0), "proportional gain, rad/rad", &L::kp},
    {"ki_1_s", Unit::kPerSecond, kNonNegative, "integral gain; ki × cycle < 0.5", &L::ki_1_s},
    {"rest_deadzone_deg", Unit::kDegree, Range::at_least(0.0, 10.0), "integrator dead zone at rest",
     &L::rest_deadzone_rad},
    {"deadzone_fade_rate_deg_s", Unit::kDegreePerS, kRate,
     "reference rate where the dead zone has faded out", &L::deadzone_fade_rate_rad_s},
    {"rest_filter_s", Unit::kSecond, Range::at_least(0.0, 60.0),
     "low-pass of the integrator's input at rest", &L::rest_filter_s},
    {"integrator_limit_deg", Unit::kDegree, Range::above(0.0, 180.0), "anti-windup clamp",
     &L::integrator_limit_rad},
    {"integrator_leak_1_s", Unit::kPerSecond, kNonNegative,
     "decay towards zero; 0 keeps static offsets", &L::integrator_leak_1_s},
    {"velocity_feedforward_s", Unit::kSecond, kNonNegative, "makes up a drive's velocity lag",
     &L::velocity_feedforward_s},
    {"accel_feedforward_s2", Unit::kSecond2, kNonNegative, "makes up a drive's acceleration lag",
     &L::accel_feedforward_s2},
}};

using P = Pointing;
const std::array<Param<P>, 2> kStow{{
    {"az_deg", Unit::kDegree, Range::half_open(0.0, 360.0), "stow azimuth, mount frame",
     &P::az_rad},
    {"el_deg", Unit::kDegree, Range::at_least(0.0, 90.0), "stow elevation, mount frame",
     &P::el_rad},
}};

using W = WorkspaceLimits;
const std::array<Param<W>, 5> kWorkspace{{
    {"min_elevation_deg", Unit::kDegree, Range::at_least(0.0, 90.0), "lowest commanded elevation",
     &W::min_elevation_rad},
    {"min_leg_transmission", Unit::kNone, kFraction, "least transmission of any leg",
     &W::min_leg_transmission},
    {"min_middle_radius_m", Unit::kMetre, kNonNegative, "least radius of the middle joints",
     &W::min_middle_radius_m},
    {"max_condition", Unit::kNone, Range::at_least(1.0), "largest condition number of the IK",
     &W::max_condition},
    {"min_forward_rcond", Unit::kNone, kFraction, "least reciprocal condition of the FK",
     &W::min_forward_rcond},
}};

using C = ControlConfig;
const std::array<Param<C>, 7> kControl{{
    {"target_lead_ms", Unit::kMsAsNs, Range::at_least(0.0, kMaxDurationMs),
     "how far ahead of SYNC the targets are meant for", &C::target_lead_ns},
    {"beta_latency_ms", Unit::kMsAsNs, Range::at_least(0.0, kMaxDurationMs),
     "from an encoder sample to its frame's timestamp", &C::beta_latency_ns},
    {"max_beta_age_ms", Unit::kMsAsNs, Range::above(0.0, kMaxDurationMs),
     "older samples make the estimate invalid", &C::max_beta_age_ns},
    {"max_plausible_error_deg", Unit::kDegree, Range::above(0.0, 180.0),
     "an estimate further from the command is not fed back", &C::max_plausible_error_rad},
    {"mode_transfer_time_s", Unit::kSecond, Range::above(0.0, kMaxDurationS),
     "bleed-out of the correction after switching to joint mode", &C::mode_transfer_time_s},
    {"fusion_crossover_s", Unit::kSecond, Range::at_least(0.0, kMaxDurationS),
     "alpha/beta fusion's time constant; 0: the beta estimate alone", &C::fusion_crossover_s},
    {"max_track_points", Unit::kCount, Range::at_least(2.0, 10'000'000.0), "longest program track",
     &C::max_track_points},
}};

}  // namespace

std::span<const Param<MountGeometry>> geometry_params() { return kGeometry; }
std::span<const Param<MountAlignment>> alignment_params() { return kAlignment; }
std::span<const Param<JointLimits>> joint_params() { return kJoints; }
std::span<const Param<TrajectoryLimits>> trajectory_params() { return kTrajectory; }
std::span<const Param<LoopGains>> gain_params() { return kGains; }
std::span<const Param<Pointing>> stow_params() { return kStow; }
std::span<const Param<WorkspaceLimits>> workspace_params() { return kWorkspace; }
std::span<const Param<ControlConfig>> control_params() { return kControl; }

std::string check_control_ranges(const ControlConfig& c) {
  for (std::string e : {check_ranges(geometry_params(), c.geometry, "geometry."),
                        check_ranges(alignment_params(), c.alignment, "alignment."),
                        check_ranges(joint_params(), c.joints, "joints."),
                        check_ranges(trajectory_params(), c.slew, "slew."),
                        check_ranges(trajectory_params(), c.track, "track."),
                        check_ranges(gain_params(), c.gains, "gains."),
                        check_ranges(stow_params(), c.stow_mount, "stow."),
                        check_ranges(workspace_params(), c.workspace, "workspace."),
                        check_ranges(control_params(), c, "")}) {
    if (!e.empty()) return e;
  }
  return {};
}

std::vector<DocRow> control_rows(const ControlConfig& c) {
  std::vector<DocRow> rows;
  append_rows(rows, geometry_params(), c.geometry, "geometry.");
  append_rows(rows, alignment_params(), c.alignment, "alignment.");
  append_rows(rows, joint_params(), c.joints, "joints.");
  append_rows(rows, trajectory_params(), c.slew, "slew.");
  append_rows(rows, trajectory_params(), c.track, "track.");
  append_rows(rows, gain_params(), c.gains, "gains.");
  append_rows(rows, stow_params(), c.stow_mount, "stow.");
  append_rows(rows, workspace_params(), c.workspace, "workspace.");
  append_rows(rows, control_params(), c, "");
  return rows;
}

}  // namespace zenith::ctl::params
