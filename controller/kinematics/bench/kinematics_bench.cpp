// Cost of the per-cycle kinematics (estimator, IK, Jacobian, margins). Run from a release build:
//   build/release/controller/kinematics/zenith_controller_kinematics_bench
#include <benchmark/benchmark.h>

#include <vector>

#include "controller/kinematics/estimator.hpp"
#include "controller/kinematics/forward_conditioning.hpp"
#include "controller/kinematics/full_pose_solver.hpp"
#include "controller/kinematics/inverse_kinematics.hpp"

namespace zenith::ctl {
namespace {

// A ring of poses over the workspace so that branch prediction sees realistic variety.
std::vector<Pointing> poses() {
  std::vector<Pointing> out;
  for (int i = 0; i < 256; ++i) {
    out.push_back({deg_to_rad(i * 137.5), deg_to_rad(10.0 + (i * 37) % 80)});
  }
  return out;
}

void BM_Estimator(benchmark::State& state) {
  std::vector<JointAngles> betas;
  for (const Pointing& p : poses()) {
    JointAngles a{};
    solve_ik(kDefaultMountGeometry, {}, p, a);
    betas.push_back(a);
  }
  size_t i = 0;
  PointingEstimate est;
  for (auto _ : state) {
    benchmark::DoNotOptimize(estimate_pointing(kDefaultMountGeometry, betas[i++ & 255], est));
    benchmark::DoNotOptimize(est);
  }
}
BENCHMARK(BM_Estimator);

void BM_IkFromNormal(benchmark::State& state) {
  std::vector<Vec3> normals;
  for (const Pointing& p : poses()) {
    normals.push_back(mid_plane_normal_from_boresight(boresight_from_pointing(p)));
  }
  size_t i = 0;
  JointAngles a{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(ik_from_normal(kDefaultMountGeometry, normals[i++ & 255], a));
    benchmark::DoNotOptimize(a);
  }
}
BENCHMARK(BM_IkFromNormal);

void BM_SolveIkWithLimits(benchmark::State& state) {
  const std::vector<Pointing> ps = poses();
  size_t i = 0;
  JointAngles a{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(solve_ik(kDefaultMountGeometry, {}, ps[i++ & 255], a));
    benchmark::DoNotOptimize(a);
  }
}
BENCHMARK(BM_SolveIkWithLimits);

void BM_IkJacobian(benchmark::State& state) {
  const Vec3 n = mid_plane_normal_from_boresight(boresight_from_pointing({1.0, 0.7}));
  JointAngles a{};
  ik_from_normal(kDefaultMountGeometry, n, a);
  for (auto _ : state) {
    auto j = ik_jacobian(kDefaultMountGeometry, n, a);
    benchmark::DoNotOptimize(j);
  }
}
BENCHMARK(BM_IkJacobian);

void BM_WorkspaceMargins(benchmark::State& state) {
  const Vec3 n = mid_plane_normal_from_boresight(boresight_from_pointing({1.0, 0.7}));
  JointAngles a{};
  ik_from_normal(kDefaultMountGeometry, n, a);
  for (auto _ : state) {
    auto m = workspace_margins(kDefaultMountGeometry, n, a);
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_WorkspaceMargins);

void BM_ForwardRcond(benchmark::State& state) {
  const Vec3 n = mid_plane_normal_from_boresight(boresight_from_pointing({1.0, 0.7}));
  JointAngles a{};
  ik_from_normal(kDefaultMountGeometry, n, a);
  for (auto _ : state) {
    benchmark::DoNotOptimize(forward_rcond(kDefaultMountGeometry, n, a));
  }
}
BENCHMARK(BM_ForwardRcond);

void BM_PointingError(benchmark::State& state) {
  const Vec3 c = boresight_from_pointing({1.0, 0.7});
  const Vec3 a = offset_boresight(c, Vec2(1e-3, -2e-3));
  for (auto _ : state) {
    auto e = pointing_error_rad(c, a);
    benchmark::DoNotOptimize(e);
  }
}
BENCHMARK(BM_PointingError);

// The full-geometry pose on a mount as built (hinges 1 mm, axes 0.3°, links 0.5 mm off), from
// its true β: once from the patent's closed form, once from the last cycle's pose (the loop's
// case: a pose 10 ms away on a 1°/s pass).
FullGeometryParams built_mount() {
  FullGeometryParams p = nominal_full_geometry(kDefaultMountGeometry);
  for (int i = 0; i < 3; ++i) {
    const double s = i == 0 ? 1.0 : (i == 1 ? -0.6 : 0.3);
    p.legs[i].lower_hinge_m += Vec3(1e-3, -0.5e-3, 0.3e-3) * s;
    p.legs[i].upper_axis += Vec3(0.0, 0.0, deg_to_rad(0.3)) * s;
    p.legs[i].upper_link_m += 0.5e-3 * s;
  }
  return p;
}

struct BuiltMountPoses {
  FullGeometry geometry{built_mount()};
  std::vector<JointAngles> betas;
  std::vector<PlatformPose> poses;
};

const BuiltMountPoses& built_mount_poses() {
  static const BuiltMountPoses out = [] {
    BuiltMountPoses m;
    for (int i = 0; i < 256; ++i) {
      JointAngles alpha{};
      solve_ik(kDefaultMountGeometry, {}, {deg_to_rad(0.01 * i), deg_to_rad(45.0 + 0.01 * i)},
               alpha);
      PlatformPose warm;
      patent_pose(kDefaultMountGeometry, m.geometry, alpha, warm);
      PoseSolution truth;
      pose_from_alpha(m.geometry, alpha, warm, {}, truth);
      m.betas.push_back(beta_readings(m.geometry, alpha, truth.pose));
      m.poses.push_back(truth.pose);
    }
    return m;
  }();
  return out;
}

void BM_FullPoseFromPatentStart(benchmark::State& state) {
  const BuiltMountPoses& m = built_mount_poses();
  size_t i = 0;
  PoseSolution s;
  for (auto _ : state) {
    const JointAngles& beta = m.betas[i++ & 255];
    PlatformPose warm;
    benchmark::DoNotOptimize(patent_pose(kDefaultMountGeometry, m.geometry, beta, warm));
    benchmark::DoNotOptimize(pose_from_beta(m.geometry, beta, warm, {}, s));
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_FullPoseFromPatentStart);

void BM_FullPoseFromLastCycle(benchmark::State& state) {
  const BuiltMountPoses& m = built_mount_poses();
  size_t i = 1;
  PoseSolution s;
  for (auto _ : state) {
    const size_t k = 1 + (i++ % 255);
    benchmark::DoNotOptimize(pose_from_beta(m.geometry, m.betas[k], m.poses[k - 1], {}, s));
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_FullPoseFromLastCycle);

}  // namespace
}  // namespace zenith::ctl

BENCHMARK_MAIN();
