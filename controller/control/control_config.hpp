// Everything the control law is configured with, in one place, with units in the names. The
// defaults are the tuning of docs/control-tuning.md for the default mount geometry.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "controller/control/site_frame.hpp"
#include "controller/control/slew_profile.hpp"
#include "controller/kinematics/full_geometry.hpp"
#include "controller/kinematics/mount_geometry.hpp"
#include "controller/kinematics/workspace_limits.hpp"

namespace zenith::ctl {

enum class ControlMode {
  kJoint,      ///< prior art: commanded pointing → IK → drive targets; β only monitored
  kWorkspace,  ///< the patent: closed on the β-based pointing estimate
};

/// Per-joint limits on the drive targets (lower joints α).
struct JointLimits {
  double min_rad = deg_to_rad(5.0);  ///< the workspace needs 9.8°..59.6° (docs/geometry.md)
  double max_rad = deg_to_rad(65.0);
  double max_rate_rad_s = deg_to_rad(10.0);
  double max_accel_rad_s2 = deg_to_rad(20.0);
};

/// The workspace loop: a PI in the tangent plane at the commanded boresight, plus feedforward.
struct LoopGains {
  /// Correction per pointing error, rad/rad. 0 by default: with position targets the trajectory
  /// is the fast path already, and a proportional term only copies β quantisation into the
  /// targets (control-tuning.md).
  double kp = 0.0;
  double ki_1_s = 10.0;  ///< integral gain, 1/s: ki·T = 0.1, no overshoot with 3 cycles of delay
  /// Dead zone of the integrator at rest: errors below it are not integrated, the excess is.
  /// At rest nothing dithers the upper encoders, so the estimate sits on a lattice of values up
  /// to 0.0150° from the truth (16-bit β, default geometry, worst at el 10°; test
  /// DeadZoneCoversTheEstimateQuantisation); integrating on would hunt between lattice values
  /// through the backlash. With the dead zone wider than that the integrator stops before the true
  /// error crosses zero, so it never reverses the drives by itself. Scale it with the encoders'
  /// resolution.
  double rest_deadzone_rad = deg_to_rad(0.016);
  /// The dead zone fades out linearly as the reference moves, reaching zero at this rate: a
  /// moving boresight sweeps β through its counts and the quantisation averages out.
  double deadzone_fade_rate_rad_s = deg_to_rad(0.1);
  /// Time constant of a low-pass on the integrator's input at rest, fading out like the dead
  /// zone: β noise (the plant's encoders carry 0.3 LSB) then stays inside the dead zone instead
  /// of walking the drives about in the backlash. Off in motion, where its phase lag would cost
  /// the loop its overshoot-free response.
  double rest_filter_s = 0.05;
  double integrator_limit_rad = deg_to_rad(1.0);  ///< |integrator| clamp (anti-windup)
  double integrator_leak_1_s = 0.0;               ///< decay towards zero; 0 keeps static offsets
  /// Offset along the trajectory velocity to make up a drive's velocity lag (s): 2ζ/ω_n for a
  /// position loop without velocity feedforward, 0 for a CSP drive that feeds its own forward.
  double velocity_feedforward_s = 0.0;
  double accel_feedforward_s2 = 0.0;  ///< the same for acceleration lag (s²)
};

struct ControlConfig {
  MountGeometry geometry = kDefaultMountGeometry;
  /// The mount as built, from a calibration (controller/calibration/calibration_file.hpp): when
  /// set, the β estimate is its pose solved by Newton (full_pose_solver.hpp) instead of the
  /// patent's closed form, which stays the fallback for a cycle where Newton does not close.
  std::optional<FullGeometryParams> calibrated_geometry;
  WorkspaceLimits workspace{};
  MountAlignment alignment{};
  JointLimits joints{};
  TrajectoryLimits slew{deg_to_rad(5.0), deg_to_rad(5.0)};   ///< point-to and stow profile
  TrajectoryLimits track{deg_to_rad(8.0), deg_to_rad(8.0)};  ///< what a program track may need
  LoopGains gains{};
  Pointing stow_mount{0.0, 0.5 * kPi};  ///< stow pointing, mount frame

  std::int64_t cycle_ns = 10'000'000;
  /// How far ahead of the cycle's SYNC the targets are meant for: sent after SYNC k, latched
  /// by the drives at SYNC k+1 and reached, through their interpolation, at SYNC k+2.
  std::int64_t target_lead_ns = 20'000'000;
  /// From an upper-encoder sample being taken to its frame's receive timestamp.
  std::int64_t beta_latency_ns = 600'000;
  /// Older samples (at the cycle's SYNC) make the estimate invalid.
  std::int64_t max_beta_age_ns = 30'000'000;
  /// An estimate this far from the command is implausible (an encoder fault, not an error to
  /// correct): it is flagged invalid and not fed back.
  double max_plausible_error_rad = deg_to_rad(2.0);
  /// Time constant with which the workspace correction is bled out after switching to joint
  /// mode (bumpless transfer).
  double mode_transfer_time_s = 1.0;
  /// α/β fusion (ControlLaw's estimate): the β estimate's difference from the α estimate,
  /// low-passed with this time constant, added to the α estimate; restarted at β when a drive
  /// reverses (its backlash changes sides). 0: the β estimate alone.
  double fusion_crossover_s = 0.0;
  std::size_t max_track_points = 100'000;
};

/// Empty when usable, else a message naming the field. Not for the real-time path.
std::string validate(const ControlConfig& config);

}  // namespace zenith::ctl
