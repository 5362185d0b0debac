// Newton / continuation forward solver of the real mechanism (maths in the header).
#include "plant/kinematics/forward_solver.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace zenith::plant {
namespace {

// The solve path must stay allocation-free: only fixed-size Eigen types.
static_assert(Matrix6d::SizeAtCompileTime == 36 && Matrix63d::SizeAtCompileTime == 18);

// Valid joint angles: finite and within [-pi, pi].
bool valid_angles(const JointAngles& a) noexcept {
  return std::all_of(a.begin(), a.end(),
                     [](double v) { return std::isfinite(v) && std::abs(v) <= std::numbers::pi; });
}

// Conditioning of J diag(1,1,1,1/R,1/R,1/R): returns {rcond, sigma_min}.
std::pair<double, double> conditioning(const Matrix6d& jacobian, double scale_m) noexcept {
  Matrix6d scaled = jacobian;
  scaled.rightCols<3>() /= scale_m;
  const Eigen::JacobiSVD<Matrix6d> svd(scaled);  // singular values only
  const auto& s = svd.singularValues();
  const double s_max = s[0];
  const double s_min = s[5];
  if (!(s_max > 0.0) || !std::isfinite(s_max)) return {0.0, 0.0};
  return {s_min / s_max, s_min};
}

}  // namespace

PlatformPose home_pose(double platform_separation_m) noexcept {
  PlatformPose pose;
  pose.position_m = Eigen::Vector3d(0.0, 0.0, platform_separation_m);
  return pose;
}

LoopClosure evaluate_loop_closure(const MechanismGeometry& geometry, const JointAngles& alpha_rad,
                                  const PlatformPose& pose) noexcept {
  LoopClosure out;
  out.d_residual_dalpha.setZero();
  for (int i = 0; i < kNumLegs; ++i) {
    const LegGeometry& leg = geometry.leg(i);
    const double alpha = alpha_rad[static_cast<std::size_t>(i)];
    const Eigen::Vector3d g = geometry.lower_middle_joint_m(i, alpha);
    const Eigen::Vector3d g_rate = geometry.lower_middle_joint_rate_m(i, alpha);
    const Eigen::Vector3d s = pose.rotation * leg.upper_hinge_m;
    const Eigen::Vector3d t = pose.rotation * leg.upper_axis;
    const Eigen::Vector3d d = pose.position_m + s - g;
    const double m = leg.upper_link_m;
    const int r0 = 2 * i;
    const int r1 = r0 + 1;
    out.residual_m[r0] = (d.squaredNorm() - m * m) / (2.0 * m);
    out.residual_m[r1] = d.dot(t);
    out.jacobian.block<1, 3>(r0, 0) = d.transpose() / m;
    out.jacobian.block<1, 3>(r0, 3) = s.cross(d).transpose() / m;
    out.jacobian.block<1, 3>(r1, 0) = t.transpose();
    out.jacobian.block<1, 3>(r1, 3) = (s.cross(t) + t.cross(d)).transpose();
    out.d_residual_dalpha(r0, i) = -d.dot(g_rate) / m;
    out.d_residual_dalpha(r1, i) = -t.dot(g_rate);
  }
  return out;
}

void apply_pose_increment(PlatformPose& pose, const Vector6d& increment) noexcept {
  pose.position_m += increment.head<3>();
  const Eigen::Vector3d phi = increment.tail<3>();
  const double angle = phi.norm();
  if (angle > 0.0) {
    pose.rotation = Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix() * pose.rotation;
  }
  // Re-orthonormalise (Gram-Schmidt on columns X, Y; Z = X x Y).
  Eigen::Matrix3d& r = pose.rotation;
  const Eigen::Vector3d x = r.col(0).normalized();
  const Eigen::Vector3d y = (r.col(1) - x.dot(r.col(1)) * x).normalized();
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = x.cross(y);
}

const char* to_string(SolveStatus status) noexcept {
  switch (status) {
    case SolveStatus::ok:
      return "ok";
    case SolveStatus::not_converged:
      return "not_converged";
    case SolveStatus::near_singular:
      return "near_singular";
    case SolveStatus::invalid_input:
      return "invalid_input";
    case SolveStatus::branch_flipped:
      return "branch_flipped";
  }
  return "unknown";
}

ForwardSolver::ForwardSolver(MechanismGeometry geometry, ForwardSolverConfig config)
    : geometry_(std::move(geometry)), config_(config), home_alpha_rad_(0.0) {
  const double l_m = geometry_.nominal_link_length_m();
  if (!(config_.platform_separation_m > 0.0) || !(config_.platform_separation_m < 2.0 * l_m)) {
    throw std::invalid_argument("ForwardSolverConfig: platform_separation_m must be in (0, 2L)");
  }
  if (config_.max_iterations < 1 || !(config_.residual_tolerance_m > 0.0) ||
      !(config_.continuation_step_rad >= 1e-4) || !(config_.min_rcond >= 0.0) ||
      !(config_.max_branch_deviation_rad > 0.0) || !(config_.max_rotation_step_rad > 0.0) ||
      !(config_.max_translation_step_m > 0.0)) {
    throw std::invalid_argument("ForwardSolverConfig: invalid tolerance, step or iteration limit");
  }
  home_alpha_rad_ = nominal::home_joint_angle_rad(config_.platform_separation_m, l_m);
  reset();
}

void ForwardSolver::reset() noexcept {
  last_good_ = ForwardResult{};
  last_good_.pose = home_pose(config_.platform_separation_m);
  last_good_.solved_alpha_rad.fill(home_alpha_rad_);
  lu_.compute(Matrix6d::Identity());
  dfda_.setZero();
}

ForwardSolver::StepOutcome ForwardSolver::newton(const JointAngles& alpha, PlatformPose& pose,
                                                 Eigen::PartialPivLU<Matrix6d>& lu, Matrix63d& dfda,
                                                 JointAngles& beta) const noexcept {
  StepOutcome out{SolveStatus::not_converged, 0, 0.0, 0.0, 0.0, false};
  LoopClosure lc = evaluate_loop_closure(geometry_, alpha, pose);
  double norm = lc.residual_m.norm();
  bool converged = false;
  for (;;) {
    if (!std::isfinite(norm)) break;
    if (norm <= config_.residual_tolerance_m) {
      converged = true;
      break;
    }
    if (out.iterations >= config_.max_iterations) break;
    ++out.iterations;
    lu.compute(lc.jacobian);
    Vector6d step = -lu.solve(lc.residual_m);
    if (!step.allFinite()) break;
    // Cap the step so that Newton cannot leap to another assembly branch.
    const double scale =
        std::min({1.0, config_.max_translation_step_m / std::max(step.head<3>().norm(), 1e-300),
                  config_.max_rotation_step_rad / std::max(step.tail<3>().norm(), 1e-300)});
    step *= scale;
    // Backtracking: halve until the residual decreases (accept the last try regardless).
    PlatformPose trial = pose;
    LoopClosure trial_lc;
    double trial_norm = 0.0;
    for (int halving = 0; halving < 6; ++halving) {
      trial = pose;
      apply_pose_increment(trial, step);
      trial_lc = evaluate_loop_closure(geometry_, alpha, trial);
      trial_norm = trial_lc.residual_m.norm();
      if (trial_norm < norm) break;
      step *= 0.5;
    }
    pose = trial;
    lc = trial_lc;
    norm = trial_norm;
  }
  out.residual_norm_m = norm;
  if (!converged) return out;

  const auto [rcond, sigma_min] = conditioning(lc.jacobian, geometry_.nominal_hinge_radius_m());
  out.rcond = rcond;
  out.sigma_min = sigma_min;
  lu.compute(lc.jacobian);
  dfda = lc.d_residual_dalpha;

  // Upper joint angles and branch check.
  bool branch_ok = pose.rotation(2, 2) > 0.0;
  for (int i = 0; i < kNumLegs; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Eigen::Vector3d g_upper = pose.rotation.transpose() *
                                    (geometry_.lower_middle_joint_m(i, alpha[k]) - pose.position_m);
    beta[k] = geometry_.upper_joint_angle_rad(i, g_upper);
    const double deviation = std::remainder(beta[k] - alpha[k], 2.0 * std::numbers::pi);
    branch_ok = branch_ok && std::cos(beta[k]) > 0.0 &&
                std::abs(deviation) <= config_.max_branch_deviation_rad;
  }
  out.branch_ok = branch_ok;
  if (!(rcond >= config_.min_rcond)) {
    out.status = SolveStatus::near_singular;
  } else if (!branch_ok) {
    out.status = SolveStatus::branch_flipped;
  } else {
    out.status = SolveStatus::ok;
  }
  return out;
}

ForwardResult ForwardSolver::failure(SolveStatus status, const StepOutcome* attempt,
                                     int iterations, int steps) const noexcept {
  ForwardResult r = last_good_;
  r.status = status;
  r.iterations = iterations;
  r.continuation_steps = steps;
  if (attempt != nullptr) {
    r.residual_norm_m = attempt->residual_norm_m;
    r.rcond = attempt->rcond;
    r.sigma_min = attempt->sigma_min;
    r.branch_ok = attempt->branch_ok;
  } else {
    r.residual_norm_m = std::numeric_limits<double>::infinity();
    r.rcond = 0.0;
    r.sigma_min = 0.0;
    r.branch_ok = false;
  }
  return r;
}

ForwardResult ForwardSolver::solve(const JointAngles& alpha_rad) noexcept {
  if (!valid_angles(alpha_rad)) return failure(SolveStatus::invalid_input, nullptr, 0, 0);

  PlatformPose pose = last_good_.pose;
  JointAngles from = last_good_.solved_alpha_rad;
  Eigen::PartialPivLU<Matrix6d> lu = lu_;
  Matrix63d dfda = dfda_;
  JointAngles beta{};
  int iterations = 0;
  int steps = 0;
  StepOutcome outcome{};

  if (!last_good_.has_solution) {
    // Cold start: converge at the home joint angles from the home pose first.
    pose = home_pose(config_.platform_separation_m);
    from.fill(home_alpha_rad_);
    outcome = newton(from, pose, lu, dfda, beta);
    iterations += outcome.iterations;
    if (outcome.status != SolveStatus::ok) {
      return failure(outcome.status, &outcome, iterations, steps);
    }
  }

  double max_change = 0.0;
  for (std::size_t k = 0; k < from.size(); ++k) {
    max_change = std::max(max_change, std::abs(alpha_rad[k] - from[k]));
  }
  const int n_steps =
      std::max(1, static_cast<int>(std::ceil(max_change / config_.continuation_step_rad)));

  JointAngles previous = from;
  for (int k = 1; k <= n_steps; ++k) {
    JointAngles target{};
    Eigen::Vector3d dalpha;
    const double fraction = static_cast<double>(k) / static_cast<double>(n_steps);
    for (std::size_t j = 0; j < target.size(); ++j) {
      target[j] = (k == n_steps) ? alpha_rad[j] : from[j] + fraction * (alpha_rad[j] - from[j]);
      dalpha[static_cast<Eigen::Index>(j)] = target[j] - previous[j];
    }
    // First-order predictor along the solution curve: J dx + (df/dalpha) dalpha = 0.
    if (dalpha.squaredNorm() > 0.0) {
      const Vector6d predicted = -lu.solve(dfda * dalpha);
      if (predicted.allFinite()) apply_pose_increment(pose, predicted);
    }
    ++steps;
    outcome = newton(target, pose, lu, dfda, beta);
    iterations += outcome.iterations;
    if (outcome.status != SolveStatus::ok) {
      return failure(outcome.status, &outcome, iterations, steps);
    }
    previous = target;
  }

  ForwardResult r;
  r.status = SolveStatus::ok;
  r.has_solution = true;
  r.pose = pose;
  r.beta_rad = beta;
  r.solved_alpha_rad = alpha_rad;
  r.iterations = iterations;
  r.continuation_steps = steps;
  r.residual_norm_m = outcome.residual_norm_m;
  r.rcond = outcome.rcond;
  r.sigma_min = outcome.sigma_min;
  r.branch_ok = outcome.branch_ok;
  last_good_ = r;
  lu_ = lu;
  dfda_ = dfda;
  return r;
}

}  // namespace zenith::plant
