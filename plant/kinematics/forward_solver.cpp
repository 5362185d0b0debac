// Newton / continuation forward solver of the real mechanism (maths in the header).
#include "plant/kinematics/forward_solver.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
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

// Conditioning of J_s = J diag(1,1,1,1/R,1/R,1/R): returns {rcond, sigma_min}. The singular values
// come from the eigenvalues of J_s^T J_s (3x cheaper than a 6x6 JacobiSVD; sigma_min is then
// accurate to ~1e-8 sigma_max, far below any useful threshold).
std::pair<double, double> conditioning(const Matrix6d& jacobian, double scale_m) noexcept {
  Matrix6d scaled = jacobian;
  scaled.rightCols<3>() /= scale_m;
  const Matrix6d normal = scaled.transpose() * scaled;
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(normal, Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) return {0.0, 0.0};
  const double lambda_max = eig.eigenvalues()[5];
  const double lambda_min = std::max(eig.eigenvalues()[0], 0.0);
  if (!(lambda_max > 0.0) || !std::isfinite(lambda_max)) return {0.0, 0.0};
  const double sigma_min = std::sqrt(lambda_min);
  return {sigma_min / std::sqrt(lambda_max), sigma_min};
}

// The continuation's straight path from (alpha, offsets) to the solve's target, s in [0, 1]; the
// last step lands on the target exactly.
struct WalkPath {
  JointAngles from_alpha;
  LinkEndOffsets from_offsets;
  const JointAngles& to_alpha;
  const LinkEndOffsets& to_offsets;

  // Largest |dalpha_i| over the path, rad.
  double span_rad() const noexcept {
    double span = 0.0;
    for (std::size_t k = 0; k < from_alpha.size(); ++k) {
      span = std::max(span, std::abs(to_alpha[k] - from_alpha[k]));
    }
    return span;
  }

  void at(double s, bool last, JointAngles& alpha, LinkEndOffsets& offsets) const noexcept {
    for (std::size_t j = 0; j < from_alpha.size(); ++j) {
      alpha[j] = last ? to_alpha[j] : from_alpha[j] + s * (to_alpha[j] - from_alpha[j]);
      offsets[j] = last ? to_offsets[j] : from_offsets[j] + s * (to_offsets[j] - from_offsets[j]);
    }
  }
};

}  // namespace

JointAngles nominal_joint_angles(double zenith_rad, double azimuth_rad) noexcept {
  const double r = nominal::kHingeRadius_m, l = nominal::kLinkLength_m;
  const double h = nominal::kPlatformSeparation_m;
  const Eigen::Vector3d n(std::sin(zenith_rad / 2) * std::cos(azimuth_rad),
                          std::sin(zenith_rad / 2) * std::sin(azimuth_rad),
                          std::cos(zenith_rad / 2));
  JointAngles a{};
  for (int i = 0; i < kNumLegs; ++i) {
    const Eigen::Vector3d e = radial_dir(i);
    const double ai = -l * n.dot(e), bi = l * n.z(), di = h / 2 - r * n.dot(e);
    a[static_cast<std::size_t>(i)] = std::atan2(bi, ai) - std::acos(di / std::hypot(ai, bi));
  }
  return a;
}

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
  if (config_.max_iterations < 1 || config_.max_continuation_attempts < 1 ||
      !(config_.residual_tolerance_m > 0.0) || !(config_.continuation_step_rad > 0.0) ||
      !(config_.min_continuation_step_rad > 0.0) ||
      !(config_.min_continuation_step_rad <= config_.continuation_step_rad) ||
      !(config_.corrector_ratio > 0.0) || !(config_.corrector_floor_m >= 0.0) ||
      !(config_.crossing_guard_rcond >= 0.0) || !(config_.crossing_ratio > 0.0) ||
      !(config_.crossing_ratio < 1.0) || !(config_.min_rcond >= 0.0) ||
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
  last_point_.alpha = last_good_.solved_alpha_rad;
  last_point_.pose = last_good_.pose;
  last_point_.beta = last_good_.solved_alpha_rad;
  last_point_.offsets = geometry_.link_end_offsets();
  last_point_.lu.compute(Matrix6d::Identity());
  last_point_.dfda.setZero();
  last_point_.dfdg.setZero();
}

SolveStatus ForwardSolver::set_geometry(const MechanismGeometry& geometry) noexcept {
  geometry_ = geometry;
  last_point_.offsets = geometry_.link_end_offsets();
  if (!last_good_.has_solution) return SolveStatus::ok;
  Point point = last_point_;
  const StepOutcome outcome = newton(point);
  if (outcome.status != SolveStatus::ok) return outcome.status;
  last_point_ = point;
  last_good_.pose = point.pose;
  last_good_.beta_rad = point.beta;
  last_good_.residual_norm_m = outcome.residual_norm_m;
  last_good_.rcond = outcome.rcond;
  last_good_.sigma_min = outcome.sigma_min;
  return SolveStatus::ok;
}

double ForwardSolver::move_m(const Vector6d& increment) const noexcept {
  return increment.head<3>().norm() +
         geometry_.nominal_hinge_radius_m() * increment.tail<3>().norm();
}

ForwardSolver::StepOutcome ForwardSolver::newton(Point& point) const noexcept {
  StepOutcome out;
  PlatformPose& pose = point.pose;
  LoopClosure lc = evaluate_loop_closure(geometry_, point.alpha, pose);
  double norm = lc.residual_m.norm();
  double previous_norm = std::numeric_limits<double>::infinity();
  constexpr double kSlowContraction = 0.7;
  bool converged = false;
  for (;;) {
    if (!std::isfinite(norm)) break;
    if (norm <= config_.residual_tolerance_m) {
      converged = true;
      break;
    }
    if (out.iterations >= config_.max_iterations) break;
    // Newton contracts at least linearly (x1/2 even at a double root) when a solution is near;
    // slower progress after a few iterations means there is none here: give up early.
    if (out.iterations >= 3 && norm > kSlowContraction * previous_norm) break;
    previous_norm = norm;
    ++out.iterations;
    point.lu.compute(lc.jacobian);
    Vector6d step = -point.lu.solve(lc.residual_m);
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
      trial_lc = evaluate_loop_closure(geometry_, point.alpha, trial);
      trial_norm = trial_lc.residual_m.norm();
      if (trial_norm < norm) break;
      step *= 0.5;
    }
    out.correction_m += move_m(step);
    pose = trial;
    lc = trial_lc;
    norm = trial_norm;
  }
  out.residual_norm_m = norm;
  if (!converged) return out;

  const auto [rcond, sigma_min] = conditioning(lc.jacobian, geometry_.nominal_hinge_radius_m());
  out.rcond = rcond;
  out.sigma_min = sigma_min;
  point.lu.compute(lc.jacobian);
  point.dfda = lc.d_residual_dalpha;
  point.dfdg = lc.jacobian.leftCols<3>();
  point.signed_rcond = point.lu.determinant() < 0.0 ? -rcond : rcond;

  // Upper joint angles and branch check.
  bool branch_ok = pose.position_m.z() > 0.0;
  for (int i = 0; i < kNumLegs; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double alpha = point.alpha[k];
    const Eigen::Vector3d g_upper =
        pose.rotation.transpose() * (geometry_.lower_middle_joint_m(i, alpha) - pose.position_m);
    const double beta = geometry_.upper_joint_angle_rad(i, g_upper);
    point.beta[k] = beta;
    const double deviation = std::remainder(beta - alpha, 2.0 * std::numbers::pi);
    branch_ok = branch_ok && std::cos(beta) * std::cos(alpha) > 0.0 &&
                std::abs(deviation) <= config_.max_branch_deviation_rad;
  }
  out.branch_ok = branch_ok;
  out.status = branch_ok ? SolveStatus::ok : SolveStatus::branch_flipped;
  return out;
}

ForwardResult ForwardSolver::failure(SolveStatus status, const StepOutcome* attempt, int iterations,
                                     int steps, int rejected,
                                     double min_path_rcond) const noexcept {
  ForwardResult r = last_good_;
  r.status = status;
  r.iterations = iterations;
  r.continuation_steps = steps;
  r.rejected_steps = rejected;
  r.min_path_rcond = min_path_rcond;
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
  return solve(alpha_rad, last_point_.offsets);
}

ForwardResult ForwardSolver::solve(const JointAngles& alpha_rad,
                                   const LinkEndOffsets& offsets_m) noexcept {
  // Every failure leaves the geometry with the last good solution's offsets.
  const auto fail = [this](SolveStatus status, const StepOutcome* attempt,
                           const WalkTally& tally) noexcept {
    geometry_.set_link_end_offsets(last_point_.offsets);
    return failure(status, attempt, tally.iterations, tally.steps, tally.rejected,
                   tally.min_path_rcond);
  };
  WalkTally tally;
  if (!valid_angles(alpha_rad)) {
    tally.min_path_rcond = 0.0;
    return fail(SolveStatus::invalid_input, nullptr, tally);
  }

  Point current = last_point_;
  StepOutcome outcome;
  if (!last_good_.has_solution) {
    // Cold start: converge at the home joint angles from the home pose first.
    current.alpha.fill(home_alpha_rad_);
    current.pose = home_pose(config_.platform_separation_m);
    geometry_.set_link_end_offsets(current.offsets);
    outcome = newton(current);
    tally.iterations += outcome.iterations;
    tally.min_path_rcond = outcome.rcond;
    if (outcome.status != SolveStatus::ok) return fail(outcome.status, &outcome, tally);
  }

  const SolveStatus walked = walk(current, alpha_rad, offsets_m, outcome, tally);
  if (walked != SolveStatus::ok) return fail(walked, &outcome, tally);
  if (!(outcome.rcond >= config_.min_rcond)) {
    return fail(SolveStatus::near_singular, &outcome, tally);
  }
  geometry_.set_link_end_offsets(current.offsets);

  ForwardResult r;
  r.status = SolveStatus::ok;
  r.has_solution = true;
  r.pose = current.pose;
  r.beta_rad = current.beta;
  r.solved_alpha_rad = alpha_rad;
  r.iterations = tally.iterations;
  r.continuation_steps = tally.steps;
  r.rejected_steps = tally.rejected;
  r.residual_norm_m = outcome.residual_norm_m;
  r.rcond = outcome.rcond;
  r.sigma_min = outcome.sigma_min;
  r.branch_ok = outcome.branch_ok;
  r.min_path_rcond = tally.min_path_rcond;
  last_good_ = r;
  last_point_ = current;
  return r;
}

SolveStatus ForwardSolver::walk(Point& current, const JointAngles& alpha_rad,
                                const LinkEndOffsets& offsets_m, StepOutcome& outcome,
                                WalkTally& tally) noexcept {
  const WalkPath path{current.alpha, current.offsets, alpha_rad, offsets_m};
  const double span_rad = path.span_rad();
  const double ds_max =
      span_rad > config_.continuation_step_rad ? config_.continuation_step_rad / span_rad : 1.0;
  const double ds_min = span_rad > 0.0 ? config_.min_continuation_step_rad / span_rad : 1.0;
  double s = 0.0;
  double ds = ds_max;
  int attempts = 0;
  int crossing_retries = 0;
  constexpr int kMaxCrossingRetries = 4;
  for (;;) {
    const bool last = s + ds >= 1.0;
    const double s_next = last ? 1.0 : s + ds;
    Point trial = current;
    path.at(s_next, last, trial.alpha, trial.offsets);
    const double predicted_m = predict(current, trial);
    ++attempts;
    outcome = newton(trial);
    tally.iterations += outcome.iterations;
    bool accepted =
        outcome.status == SolveStatus::ok &&
        outcome.correction_m <= config_.corrector_ratio * predicted_m + config_.corrector_floor_m;
    if (accepted) {
      // Singularity guard (see the header).
      const double d_from = current.signed_rcond;
      const double d_to = trial.signed_rcond;
      const bool guard_ok = std::abs(d_to) >= config_.crossing_guard_rcond ||
                            std::abs(d_to) >= config_.crossing_ratio * std::abs(d_from);
      if (!guard_ok && d_from * d_to < 0.0 && crossing_retries < kMaxCrossingRetries && !last) {
        // Crossed, but landed next to the singular surface: redo the step with the crossing
        // (linear estimate) mid-step.
        ++crossing_retries;
        ++tally.rejected;
        const double fraction = d_from / (d_from - d_to);
        ds = std::max(2.0 * fraction * ds, ds_min);
        continue;
      }
      accepted = guard_ok;
    }
    if (accepted) {
      ++tally.steps;
      crossing_retries = 0;
      tally.min_path_rcond = std::min(tally.min_path_rcond, outcome.rcond);
      current = trial;
      s = s_next;
      if (last) return SolveStatus::ok;
      ds = std::min(2.0 * ds, ds_max);
    } else {
      ++tally.rejected;
      ds *= 0.5;
      if (ds < ds_min || attempts >= config_.max_continuation_attempts) {
        // Could not follow the branch any further: the legs cannot close on it (fold), or it is
        // singular, or it flips; keep the last good solution.
        // A converged step that the guard or the corrector check rejected: near a singularity.
        tally.min_path_rcond = std::min(tally.min_path_rcond, outcome.rcond);
        return outcome.status == SolveStatus::ok ? SolveStatus::near_singular : outcome.status;
      }
    }
    if (attempts >= config_.max_continuation_attempts) return SolveStatus::not_converged;
  }
}

double ForwardSolver::predict(const Point& current, Point& trial) noexcept {
  // First-order predictor along the solution curve: J dx + (df/dalpha) dalpha
  // + sum_i (df/dG_i) dG_i = 0, dG_i the move of middle joint i by its offset's change.
  Eigen::Vector3d dalpha;
  for (std::size_t j = 0; j < trial.alpha.size(); ++j) {
    dalpha[static_cast<Eigen::Index>(j)] = trial.alpha[j] - current.alpha[j];
  }
  Vector6d rhs = current.dfda * dalpha;
  for (int i = 0; i < kNumLegs; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Eigen::Vector3d d_offset = trial.offsets[k] - current.offsets[k];
    if (d_offset.isZero(0.0)) continue;
    const Eigen::Vector3d dg = geometry_.lower_link_frame_to_base(i, current.alpha[k], d_offset);
    rhs[2 * i] -= current.dfdg.row(2 * i).dot(dg);
    rhs[2 * i + 1] -= current.dfdg.row(2 * i + 1).dot(dg);
  }
  geometry_.set_link_end_offsets(trial.offsets);
  const Vector6d predicted = -current.lu.solve(rhs);
  if (!predicted.allFinite()) return 0.0;
  apply_pose_increment(trial.pose, predicted);
  return move_m(predicted);
}

}  // namespace zenith::plant
