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
// Solve: Newton with a step cap and backtracking, from a warm start (the previous solution plus a
// first-order predictor dx = -J^-1 (df/dalpha) dalpha). Changes of alpha larger than
// continuation_step_rad are walked in equal steps no larger than that; a cold start (first call, or
// after reset()) converges at the home pose (R = I, p = (0, 0, H), alpha_i = asin(H / 2L)) and
// walks from there, so the solution stays on the physical, mirror-like assembly branch.
//
// Conditioning figure: rcond = sigma_min / sigma_max of the column-scaled Jacobian
// J_s = J diag(1, 1, 1, 1/R, 1/R, 1/R) (R = nominal hinge radius, so that all six columns are in
// metres per metre); sigma_min of J_s is reported too. rcond < min_rcond gives near_singular.
//
// Branch check (expected: the mirror-like assembly): for every leg cos(beta_i) > 0 (the middle joint
// is inboard of the upper hinge, like the lower one) and |beta_i - alpha_i| <= max_branch_deviation,
// and the platform is upright (Z . z > 0).
//
// Failure policy: any status other than ok leaves the solver state at the last good solution; the
// result then carries that last good pose/beta (solved_alpha_rad says which alpha they belong to),
// while iterations / residual / rcond / branch_ok describe the failed attempt.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <cstdint>
#include <numbers>

#include "plant/kinematics/mechanism_geometry.hpp"
#include "plant/kinematics/nominal_geometry.hpp"

namespace zenith::plant {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix63d = Eigen::Matrix<double, 6, 3>;
using JointAngles = std::array<double, kNumLegs>;  ///< one angle per leg, rad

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
  int max_iterations = 20;
  /// Convergence: ||f||_2 <= this, m.
  double residual_tolerance_m = 1e-13;
  /// Largest change of any alpha solved in one step; larger changes are walked in steps, rad
  /// (at least 1e-4).
  double continuation_step_rad = 2.0 * std::numbers::pi / 180.0;
  /// near_singular below this reciprocal condition number of the scaled Jacobian.
  double min_rcond = 1e-3;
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
  int continuation_steps = 0;      ///< alpha steps walked in this call (1 = direct warm solve)
  double residual_norm_m = 0.0;    ///< ||f||_2 at the end of this call's (last) attempt
  double rcond = 0.0;              ///< sigma_min / sigma_max of the scaled Jacobian, same point
  double sigma_min = 0.0;          ///< sigma_min of the scaled Jacobian, same point
  bool branch_ok = false;          ///< branch check of this call's (last) attempt
};

/// Stateful forward solver: keeps the last good solution as the warm start of the next call.
class ForwardSolver {
 public:
  /// Throws std::invalid_argument for an invalid config (not on the solve path).
  explicit ForwardSolver(MechanismGeometry geometry, ForwardSolverConfig config = {});

  /// Solves for the given true lower joint angles. Never throws, never allocates.
  ForwardResult solve(const JointAngles& alpha_rad) noexcept;

  /// Forgets the warm start: the next solve is a cold start from the home pose.
  void reset() noexcept;

  bool has_solution() const noexcept { return last_good_.has_solution; }
  /// The last good result (status ok), or a default result if there is none.
  const ForwardResult& last_good() const noexcept { return last_good_; }

  const MechanismGeometry& geometry() const noexcept { return geometry_; }
  const ForwardSolverConfig& config() const noexcept { return config_; }
  double home_joint_angle_rad() const noexcept { return home_alpha_rad_; }

 private:
  struct StepOutcome {
    SolveStatus status;
    int iterations;
    double residual_norm_m;
    double rcond;
    double sigma_min;
    bool branch_ok;
  };
  // Newton at fixed alpha from `pose` (updated in place). On convergence also fills `lu` and
  // `dfda` at the solution (for the next predictor) and `beta`.
  StepOutcome newton(const JointAngles& alpha, PlatformPose& pose, Eigen::PartialPivLU<Matrix6d>& lu,
                     Matrix63d& dfda, JointAngles& beta) const noexcept;
  ForwardResult failure(SolveStatus status, const StepOutcome* attempt, int iterations,
                        int steps) const noexcept;

  MechanismGeometry geometry_;
  ForwardSolverConfig config_;
  double home_alpha_rad_;
  ForwardResult last_good_;
  // Warm-start data at last_good_: LU of the Jacobian and df/dalpha, for the predictor.
  Eigen::PartialPivLU<Matrix6d> lu_;
  Matrix63d dfda_ = Matrix63d::Zero();
};

}  // namespace zenith::plant
