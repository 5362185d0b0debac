#include "controller/kinematics/full_pose_solver.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>

#include "controller/kinematics/estimator.hpp"

namespace zenith::ctl {
namespace {

using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

// One leg's closure as the solver sees it: a point x known in the moving frame, and the circle
// (centre c, axis n, radius r) in the fixed frame it must lie on.
struct Closure {
  Vec3 x;
  Vec3 c;
  Vec3 n;
  double r;
};

bool finite(const JointAngles& a) noexcept {
  return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]);
}

double residuals(const std::array<Closure, 3>& legs, const Mat3& rotation, const Vec3& position,
                 Vec6& f, Mat6& jacobian) noexcept {
  double largest = 0.0;
  for (int i = 0; i < 3; ++i) {
    const Closure& k = legs[i];
    const Vec3 w = rotation * k.x;
    const Vec3 d = w + position - k.c;
    f(2 * i) = k.n.dot(d);
    f(2 * i + 1) = (d.squaredNorm() - k.r * k.r) / (2.0 * k.r);
    jacobian.block<1, 3>(2 * i, 0) = k.n.transpose();
    jacobian.block<1, 3>(2 * i, 3) = w.cross(k.n).transpose();
    jacobian.block<1, 3>(2 * i + 1, 0) = d.transpose() / k.r;
    jacobian.block<1, 3>(2 * i + 1, 3) = w.cross(d).transpose() / k.r;
    largest = std::max({largest, std::abs(f(2 * i)), std::abs(f(2 * i + 1))});
  }
  return largest;
}

// Newton on the three closures, the moving frame's pose in the fixed frame starting at `warm`.
KinStatus solve(const std::array<Closure, 3>& legs, const PlatformPose& warm,
                const PoseSolverSettings& settings, PoseSolution& solution) noexcept {
  Mat3 rotation = warm.rotation;
  Vec3 position = warm.position_m;
  Vec6 f;
  Mat6 jacobian;
  for (int iteration = 1; iteration <= settings.max_iterations; ++iteration) {
    residuals(legs, rotation, position, f, jacobian);
    const Eigen::PartialPivLU<Mat6> lu(jacobian);
    // A singular Jacobian gives an LU with a zero pivot: its determinant tells.
    if (!(std::abs(lu.determinant()) > 1e-30)) return KinStatus::kDegenerate;
    const Vec6 step = lu.solve(-f);
    if (!step.allFinite()) return KinStatus::kDegenerate;
    position += step.head<3>();
    const Vec3 phi = step.tail<3>();
    const double angle = phi.norm();
    if (angle > 0.0) rotation = Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix() * rotation;
    if (step.lpNorm<Eigen::Infinity>() < settings.step_tolerance ||
        iteration == settings.max_iterations) {
      const double residual = residuals(legs, rotation, position, f, jacobian);
      if (!(residual <= settings.residual_tolerance_m)) return KinStatus::kUnreachable;
      solution.pose.rotation = rotation;
      solution.pose.position_m = position;
      solution.iterations = iteration;
      solution.residual_m = residual;
      return KinStatus::kOk;
    }
  }
  return KinStatus::kUnreachable;
}

PlatformPose inverse(const PlatformPose& pose) noexcept {
  PlatformPose out;
  out.rotation = pose.rotation.transpose();
  out.position_m = -(out.rotation * pose.position_m);
  return out;
}

// The closures of one side's joint angles: the middle joints from the angles (in the frame of
// the side that carries them) and the other side's link circles they must lie on.
std::array<Closure, 3> closures(const FullGeometry& geometry, const JointAngles& angles_rad,
                                bool from_upper) noexcept {
  std::array<Closure, 3> legs;
  for (int i = 0; i < 3; ++i) {
    const FullLeg& leg = geometry.params().legs[i];
    legs[i] = from_upper ? Closure{geometry.upper_middle_joint_m(i, angles_rad[i]),
                                   leg.lower_hinge_m, leg.lower_axis, leg.lower_link_m}
                         : Closure{geometry.lower_middle_joint_m(i, angles_rad[i]),
                                   leg.upper_hinge_m, leg.upper_axis, leg.upper_link_m};
  }
  return legs;
}

}  // namespace

KinStatus patent_pose(const MountGeometry& nominal, const FullGeometry& geometry,
                      const JointAngles& beta_measured_rad, PlatformPose& pose) noexcept {
  JointAngles beta{};
  for (int i = 0; i < 3; ++i) {
    beta[i] = beta_measured_rad[i] - geometry.params().legs[i].beta_zero_offset_rad;
  }
  PointingEstimate estimate;
  if (const KinStatus s = estimate_pointing(nominal, beta, estimate); s != KinStatus::kOk) return s;
  pose = mirror_pose(estimate);
  return KinStatus::kOk;
}

PlatformPose mirror_pose(const PointingEstimate& estimate) noexcept {
  const Vec3& n = estimate.mid_plane_normal;
  PlatformPose pose;
  pose.rotation = (Mat3::Identity() - 2.0 * n * n.transpose()) * Vec3(1.0, 1.0, -1.0).asDiagonal();
  pose.position_m = estimate.platform_separation_m * n;
  return pose;
}

KinStatus pose_from_beta(const FullGeometry& geometry, const JointAngles& beta_measured_rad,
                         const PlatformPose& warm, const PoseSolverSettings& settings,
                         PoseSolution& solution) noexcept {
  if (!finite(beta_measured_rad)) return KinStatus::kInvalidInput;
  return solve(closures(geometry, beta_measured_rad, true), warm, settings, solution);
}

KinStatus pose_from_alpha(const FullGeometry& geometry, const JointAngles& alpha_rad,
                          const PlatformPose& warm, const PoseSolverSettings& settings,
                          PoseSolution& solution) noexcept {
  if (!finite(alpha_rad)) return KinStatus::kInvalidInput;
  // Solved as the base's pose in the upper frame, then inverted.
  PoseSolution base_in_upper;
  const KinStatus s =
      solve(closures(geometry, alpha_rad, false), inverse(warm), settings, base_in_upper);
  if (s != KinStatus::kOk) return s;
  solution = base_in_upper;
  solution.pose = inverse(base_in_upper.pose);
  return KinStatus::kOk;
}

JointAngles beta_readings(const FullGeometry& geometry, const JointAngles& alpha_rad,
                          const PlatformPose& pose) noexcept {
  JointAngles beta{};
  for (int i = 0; i < 3; ++i) {
    const Vec3 middle_upper = pose.rotation.transpose() *
                              (geometry.lower_middle_joint_m(i, alpha_rad[i]) - pose.position_m);
    beta[i] = geometry.measured_beta_rad(i, middle_upper);
  }
  return beta;
}

Vec3 rf_boresight(const FullGeometry& geometry, const PlatformPose& pose) noexcept {
  return pose.rotation * geometry.boresight_upper();
}

}  // namespace zenith::ctl
