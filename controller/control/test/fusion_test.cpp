// α/β fusion (ControlConfig::fusion_crossover_s): the β estimate's quantisation averaged out
// against the drives' finer encoders, and what the drives cannot see taken from β at once.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "controller/control/control_law.hpp"
#include "controller/kinematics/estimator.hpp"
#include "controller/kinematics/inverse_kinematics.hpp"
#include "tools/testing/allocation_counter.hpp"

namespace zenith::ctl {
namespace {

constexpr double kCountRad = 2.0 * kPi / 65536.0;

// The nominal mount at the pose its IK gives for `p`, the upper encoders read to whole counts
// (their quantisation, as a 16-bit encoder), the drives `alpha_lag` behind the joints (their
// backlash taken up the other way), both at the SYNC.
ControlInputs readings(const Pointing& p, std::int64_t sync_ns, const JointAngles& alpha_lag,
                       Vec3& truth) {
  ControlInputs in;
  in.sync_ns = sync_ns;
  EXPECT_EQ(solve_ik(kDefaultMountGeometry, {}, p, in.alpha_actual_rad), KinStatus::kOk);
  in.alpha_actual_valid = true;
  const FullGeometry g(nominal_full_geometry(kDefaultMountGeometry));
  PlatformPose warm;
  EXPECT_EQ(patent_pose(kDefaultMountGeometry, g, in.alpha_actual_rad, warm), KinStatus::kOk);
  PoseSolution pose;
  EXPECT_EQ(pose_from_alpha(g, in.alpha_actual_rad, warm, {}, pose), KinStatus::kOk);
  const JointAngles beta = beta_readings(g, in.alpha_actual_rad, pose.pose);
  for (int i = 0; i < 3; ++i) {
    in.beta[i] = {(std::floor(beta[i] / kCountRad) + 0.5) * kCountRad, sync_ns + 600'000, true};
  }
  truth = rf_boresight(g, pose.pose);
  for (int i = 0; i < 3; ++i) in.alpha_actual_rad[i] -= alpha_lag[i];
  return in;
}

struct Sweep {
  double rms_rad = 0.0;
  std::vector<double> errors_rad;
};

// A slow sweep (the quantisation's error changes from cycle to cycle) and, from cycle `shift_at`
// on, leg 0's drive reading `shift_rad` behind its joint.
Sweep sweep(double crossover_s, int shift_at = 1 << 30, double shift_rad = 0.0) {
  ControlConfig c;
  c.fusion_crossover_s = crossover_s;
  ControlLaw law(c);
  Vec3 truth;
  law.reset(readings({1.0, 0.8}, 0, {}, truth));
  Sweep run;
  double sum = 0.0;
  for (int k = 1; k <= 400; ++k) {
    const JointAngles lag{k >= shift_at ? shift_rad : 0.0, 0.0, 0.0};
    ControlInputs in =
        readings({1.0 + 2e-5 * k, 0.8 + 1e-5 * k}, std::int64_t{k} * 10'000'000, lag, truth);
    ControlOutputs out;
    const long before = zenith::testing::allocation_count();
    law.step(in, out);
    EXPECT_EQ(zenith::testing::allocation_count(), before);
    EXPECT_FALSE(out.flags.estimate_invalid) << k;
    const double e = great_circle_rad(out.beta_estimate, truth);
    run.errors_rad.push_back(e);
    if (k > 100) sum += e * e;
  }
  run.rms_rad = std::sqrt(sum / 300.0);
  return run;
}

TEST(Fusion, AveragesTheUpperEncodersQuantisation) {
  const Sweep beta_alone = sweep(0.0);
  const Sweep fused = sweep(0.5);
  EXPECT_GT(beta_alone.rms_rad, 0.2 * kCountRad);  // the quantisation shows
  EXPECT_LT(fused.rms_rad, 0.5 * beta_alone.rms_rad);
}

TEST(Fusion, TakesWhatTheDrivesCannotSeeFromTheUpperEncodersAtOnce) {
  // 0.05°, a gear's backlash: the load moved the joint across it, the motor stayed.
  const Sweep fused = sweep(0.5, 200, deg_to_rad(0.05));
  const Sweep beta_alone = sweep(0.0, 200, deg_to_rad(0.05));
  for (int k = 199; k < 400; ++k) {  // from the cycle of the shift (index 199) on
    EXPECT_LT(fused.errors_rad[k], beta_alone.errors_rad[k] + 1.5 * kCountRad) << "cycle " << k + 1;
  }
}

TEST(Fusion, IsOffByDefault) {
  EXPECT_EQ(ControlConfig{}.fusion_crossover_s, 0.0);
  ControlConfig bad;
  bad.fusion_crossover_s = -1.0;
  EXPECT_NE(validate(bad).find("fusion_crossover_s"), std::string::npos) << validate(bad);
}

}  // namespace
}  // namespace zenith::ctl
