// Forward kinematics of the real 3RSR mechanism for the plant emulator: from the true lower joint
// angles alpha_1..3 to the upper platform pose and the upper joint angles beta_1..3 that the
// emulated encoders report. Runs every plant tick (1 kHz): the solve path is noexcept, uses
// fixed-size Eigen only and never allocates.
//
// Unknowns: the upper platform pose, rotation R (upper-frame vectors to base frame) and position
// p = C (base frame). With G_i = G_i(alpha_i) from the lower link (mechanism_geometry.hpp), s_i =
// R Q_i, t_i = R T_i and d_i = p + s_i - G_i, the six loop-closure residuals are, per leg i:
//   f_{2i}   = (d_i . d_i - m_i^2) / (2 m_i)   upper link length (scaled to metres, ~ |d_i| - m_i)
//   f_{2i+1} = d_i . t_i                       upper link lies in the plane normal to its axis
// Both are in metres. The Jacobian is taken w.r.t. x = [dp (m); dphi (rad)] with the LEFT
// multiplicative update R <- exp([dphi]x) R (dphi in the base frame), p <- p + dp:
//   df_{2i}/dp = d_i^T / m_i,   df_{2i}/dphi = (s_i x d_i)^T / m_i
//   df_{2i+1}/dp = t_i^T,       df_{2i+1}/dphi = (s_i x t_i + t_i x d_i)^T
//   df_{2i}/dalpha_i = -d_i . G_i' / m_i,   df_{2i+1}/dalpha_i = -t_i . G_i'
//
// Solve: damped Newton (step caps, backtracking) from a warm start: the previous solution moved by
// the first-order predictor dx = -J^-1 (df/dalpha) dalpha. The change of alpha since the last good
// solution is walked by predictor-corrector continuation with step-size control: a step is taken
// no larger than continuation_step_rad (in max |dalpha_i|), and accepted only if the corrector
// converges and moves the pose by at most corrector_ratio x the predicted move (+ a floor), else it
// is halved (down to min_continuation_step_rad). Near a singularity (rcond below
// crossing_guard_rcond) the signed conditioning d = sign(det J) rcond must not drop below
// crossing_ratio x its value at the step's start: the walk approaches a singular surface in steps
// that shrink with the distance to it, and crosses it (d changes sign) with a step placed so that
// the crossing falls mid-step, never landing next to it. This keeps the solver on the branch it is
// on through the mechanism's bifurcations, where another assembly branch crosses or comes close. A
// cold start (first call, or after reset()) first converges at the home joint angles alpha_i =
// asin(H / 2L) from the home pose (R = I, p = (0, 0, H)) and walks from there. At 1 kHz the walk
// is one step: one predictor, usually one Newton iteration.
//
// Conditioning figure: rcond = sigma_min / sigma_max of the column-scaled Jacobian
// J_s = J diag(1, 1, 1, 1/R, 1/R, 1/R) (R = nominal hinge radius, so that all six columns are in
// metres per metre), from the eigenvalues of J_s^T J_s; sigma_min of J_s is reported too. A final
// pose with rcond < min_rcond gives near_singular; intermediate continuation steps may pass closer
// (the branch is smooth through a crossing, and the step control guards the branch).
//
// Forward singularities met on the mirror branch (found with this solver; tests
// FlatDesignCrossesItsSingularRing... and DefaultDesignIsWellConditioned...). The project's
// first, flat design (R 0.1, L 0.08, H 0.024 m) has a ring around zenith where det J changes
// sign: zenith angle 13.8 deg towards a leg (2 asin(H / 2R): the mid-plane passes that leg's
// lower hinge, P_i = Q_i) to 15.2 deg between legs. There an asymmetric assembly crosses the
// mirror one (transcritical bifurcation). Geometry errors unfold it: the branch either continues
// smoothly onto the asymmetric side or ends in a fold the mechanism cannot pass (0.1 mm on one
// link: at ~5 deg zenith); the solver then returns not_converged / near_singular and keeps the
// last good pose. The current default (R 0.1, L 0.3, H 0.33 m) has no such ring down to el 10 deg
// (rcond >= 0.018).
//
// Branch check (expected: the mirror-like assembly): for every leg the middle joint is on the
// same side of its upper hinge as of its lower one (cos(beta_i) cos(alpha_i) > 0) and
// |beta_i - alpha_i| <= max_branch_deviation_rad, and the upper platform is above the base
// (C . z > 0).
//
// Failure policy: any status other than ok leaves the solver state at the last good solution; the
// result then carries that last good pose/beta (solved_alpha_rad says which alpha they belong to),
// while iterations / residual / rcond / branch_ok describe the failed attempt.
//
// Load-dependent middle-joint offsets (MechanismGeometry::set_link_end_offsets: joint clearance,
// link compliance) are an input of the solve like alpha: solve(alpha, offsets) walks both from
// the last good solution's values together, the predictor taking both into account
// (df/do_i = -[d_i^T / m_i; t_i^T] dG_i/do_i), so that a change of the load moves the solution
// along its branch as a change of alpha does. A slow change of the rest of the geometry (thermal
// expansion) is set_geometry(): it re-converges the warm start at its alpha on the new geometry.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <cstdint>
#include <limits>
#include <numbers>

#include "plant/kinematics/mechanism_geometry.hpp"
#include "plant/kinematics/nominal_geometry.hpp"

namespace zenith::plant {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix63d = Eigen::Matrix<double, 6, 3>;
using JointAngles = std::array<double, kNumLegs>;  ///< one angle per leg, rad

/// The nominal mount's joint angles with its boresight at (zenith, azimuth) from the base's z
/// axis (DESIGN.md §2, the ideal inverse kinematics); they are also its upper joint angles.
JointAngles nominal_joint_angles(double zenith_rad, double azimuth_rad) noexcept;

/// Upper platform pose: x_base = rotation * x_upper + position_m.
struct PlatformPose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< C in the base frame
};

/// Home pose: R = I, C = (0, 0, H).
PlatformPose home_pose(double platform_separation_m) noexcept;

/// Loop-closure residuals and their derivatives at one (alpha, pose), see the header comment.
struct LoopClosure {
  Vector6d residual_m;          ///< [f_0 .. f_5], m
  Matrix6d jacobian;            ///< d f / d [dp (m); dphi (rad)], left-multiplicative rotation
  Matrix63d d_residual_dalpha;  ///< d f / d alpha, m/rad
};

LoopClosure evaluate_loop_closure(const MechanismGeometry& geometry, const JointAngles& alpha_rad,
                                  const PlatformPose& pose) noexcept;

/// Applies x = [dp; dphi]: R <- exp([dphi]x) R (re-orthonormalised), p <- p + dp.
void apply_pose_increment(PlatformPose& pose, const Vector6d& increment) noexcept;

enum class SolveStatus : std::uint8_t {
  ok,              ///< converged, well conditioned, on the expected branch
  not_converged,   ///< Newton did not reach the tolerance (e.g. the legs cannot close)
  near_singular,   ///< converged but rcond < min_rcond: at or near a singularity
  invalid_input,   ///< an alpha that is not finite or outside [-pi, pi]
  branch_flipped,  ///< converged onto another assembly branch (branch check failed)
};

const char* to_string(SolveStatus status) noexcept;

struct ForwardSolverConfig {
  /// H, for the home pose and home joint angle of the cold start, m.
  double platform_separation_m = nominal::kPlatformSeparation_m;
  /// Newton iterations allowed per continuation step.
  int max_iterations = 8;
  /// Convergence: ||f||_2 <= this, m.
  double residual_tolerance_m = 1e-15;
  /// Largest continuation step, in max_i |dalpha_i|, rad.
  double continuation_step_rad = 2.0 * std::numbers::pi / 180.0;
  /// Smallest continuation step before the walk gives up, rad.
  double min_continuation_step_rad = 1e-5;
  /// Continuation attempts (accepted + rejected) allowed per call.
  int max_continuation_attempts = 500;
  /// Step acceptance: corrector move <= ratio x predictor move + floor (moves as |dp| + R |dphi|).
  double corrector_ratio = 0.3;
  double corrector_floor_m = 1e-9;
  /// Singularity guard: below this rcond a step may not reduce |d| by more than crossing_ratio.
  double crossing_guard_rcond = 5e-3;
  double crossing_ratio = 0.5;
  /// near_singular below this reciprocal condition number of the scaled Jacobian.
  double min_rcond = 1e-4;
  /// Branch check: largest accepted |beta_i - alpha_i|, rad.
  double max_branch_deviation_rad = 30.0 * std::numbers::pi / 180.0;
  /// Newton step caps (the step is scaled down to respect both), rad and m.
  double max_rotation_step_rad = 0.1;
  double max_translation_step_m = 0.01;
};

struct ForwardResult {
  SolveStatus status = SolveStatus::invalid_input;
  /// pose/beta_rad/solved_alpha_rad hold a good solution (this call's, or the last good one).
  bool has_solution = false;
  PlatformPose pose;
  JointAngles beta_rad{};          ///< upper joint angles of pose
  JointAngles solved_alpha_rad{};  ///< the alpha that pose belongs to (== input when ok)
  int iterations = 0;              ///< Newton iterations spent in this call (all steps)
  int continuation_steps = 0;      ///< accepted alpha steps in this call (1 = direct warm solve)
  int rejected_steps = 0;          ///< continuation steps rejected and halved in this call
  double residual_norm_m = 0.0;    ///< ||f||_2 at the end of this call's (last) attempt
  double rcond = 0.0;              ///< sigma_min / sigma_max of the scaled Jacobian, same point
  double sigma_min = 0.0;          ///< sigma_min of the scaled Jacobian, same point
  bool branch_ok = false;          ///< branch check of this call's (last) attempt
  double min_path_rcond = 0.0;     ///< smallest rcond met on this call's walk
};

/// Stateful forward solver: keeps the last good solution as the warm start of the next call.
class ForwardSolver {
 public:
  /// Throws std::invalid_argument for an invalid config (not on the solve path).
  explicit ForwardSolver(MechanismGeometry geometry, ForwardSolverConfig config = {});

  /// Solves for the given true lower joint angles. Never throws, never allocates.
  ForwardResult solve(const JointAngles& alpha_rad) noexcept;
  /// The same with new middle-joint offsets (the geometry's once solved; the last good ones on
  /// failure).
  ForwardResult solve(const JointAngles& alpha_rad, const LinkEndOffsets& offsets_m) noexcept;

  /// Replaces the geometry (its link-end offsets included) and re-converges the warm start at its
  /// alpha on it (a few Newton iterations for a small change). Returns that Newton's status; on a
  /// failure the geometry is replaced all the same and the warm start kept as it was. Never
  /// throws, never allocates.
  SolveStatus set_geometry(const MechanismGeometry& geometry) noexcept;

  /// Forgets the warm start: the next solve is a cold start from the home pose.
  void reset() noexcept;

  bool has_solution() const noexcept { return last_good_.has_solution; }
  /// The last good result (status ok), or a default result if there is none.
  const ForwardResult& last_good() const noexcept { return last_good_; }

  const MechanismGeometry& geometry() const noexcept { return geometry_; }
  const ForwardSolverConfig& config() const noexcept { return config_; }
  double home_joint_angle_rad() const noexcept { return home_alpha_rad_; }

 private:
  // A converged point of the walk, with what the predictor needs.
  struct Point {
    JointAngles alpha{};
    PlatformPose pose;
    JointAngles beta{};
    LinkEndOffsets offsets = zero_vectors();  // the middle-joint offsets it was solved with
    Eigen::PartialPivLU<Matrix6d> lu;         // of J at (alpha, pose)
    Matrix63d dfda = Matrix63d::Zero();
    Matrix63d dfdg = Matrix63d::Zero();  // -df/dG_i: rows 2i, 2i+1 are d_i^T / m_i, t_i^T
    double signed_rcond = 0.0;           // sign(det J) rcond
  };
  struct StepOutcome {
    SolveStatus status = SolveStatus::not_converged;  // ok, not_converged, branch_flipped
    int iterations = 0;
    double residual_norm_m = 0.0;
    double correction_m = 0.0;  // sum of applied Newton moves, |dp| + R |dphi|
    double rcond = 0.0;
    double sigma_min = 0.0;
    bool branch_ok = false;
  };
  // What a solve spent and met on its way, for its result.
  struct WalkTally {
    int iterations = 0;
    int steps = 0;
    int rejected = 0;
    double min_path_rcond = std::numeric_limits<double>::infinity();
  };
  // Newton at point.alpha from point.pose (updated in place); on convergence fills lu, dfda, beta
  // and the conditioning. Never reports near_singular (the caller decides).
  StepOutcome newton(Point& point) const noexcept;
  // The predictor-corrector walk from current (updated to each accepted point) to (alpha_rad,
  // offsets_m); outcome is the last corrector's. Returns ok, or why the walk stopped.
  SolveStatus walk(Point& current, const JointAngles& alpha_rad, const LinkEndOffsets& offsets_m,
                   StepOutcome& outcome, WalkTally& tally) noexcept;
  // Moves trial.pose by the first-order predictor from current to trial's (alpha, offsets) and
  // sets the geometry's offsets to trial's; returns the predicted move, m (0 if none).
  double predict(const Point& current, Point& trial) noexcept;
  double move_m(const Vector6d& increment) const noexcept;
  ForwardResult failure(SolveStatus status, const StepOutcome* attempt, int iterations, int steps,
                        int rejected, double min_path_rcond) const noexcept;

  MechanismGeometry geometry_;
  ForwardSolverConfig config_;
  double home_alpha_rad_;
  ForwardResult last_good_;
  Point last_point_;  // warm start: the point of last_good_
};

}  // namespace zenith::plant
