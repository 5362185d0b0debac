// The per-cycle kinematics must not touch the heap: every call here runs in the 10 ms loop.
#include <gtest/gtest.h>

#include "controller/kinematics/estimator.hpp"
#include "controller/kinematics/forward_conditioning.hpp"
#include "controller/kinematics/inverse_kinematics.hpp"
#include "tools/testing/allocation_counter.hpp"

namespace zenith::ctl {
namespace {

TEST(NoAllocation, PerCycleKinematicsAllocatesNothing) {
  const MountGeometry& g = kDefaultMountGeometry;
  double sink = 0.0;
  const long before = zenith::testing::allocation_count();
  for (int i = 0; i < 100; ++i) {
    const Pointing p{deg_to_rad(3.7 * i), deg_to_rad(10.0 + 0.8 * i)};
    JointAngles alpha{};
    WorkspaceMargins m;
    ASSERT_EQ(solve_ik(g, {}, p, alpha, &m), KinStatus::kOk);
    PointingEstimate est;
    ASSERT_EQ(estimate_pointing(g, alpha, est), KinStatus::kOk);
    const Vec3 b = boresight_from_pointing(p);
    sink += pointing_error_rad(b, est.boresight).norm() + offset_boresight(b, Vec2(1e-3, 0)).x();
    sink += ik_jacobian(g, est.mid_plane_normal, alpha).norm() +
            forward_rcond(g, est.mid_plane_normal, alpha);
    sink += tangent_velocity_rad_s(p, 0.01, 0.02).norm();
  }
  EXPECT_EQ(zenith::testing::allocation_count(), before);
  EXPECT_TRUE(std::isfinite(sink));
  // The counter itself works: an allocation is seen.
  auto* probe = new int(1);
  EXPECT_GT(zenith::testing::allocation_count(), before);
  delete probe;
}

}  // namespace
}  // namespace zenith::ctl
