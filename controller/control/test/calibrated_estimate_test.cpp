// The control law on a calibrated mount: its β estimate is the calibrated geometry's pose
// (full_pose_solver.hpp), and a calibration of the nominal mount changes nothing.
#include <gtest/gtest.h>

#include <vector>

#include "controller/control/control_law.hpp"
#include "controller/control/simple_mount_model.hpp"
#include "controller/kinematics/estimator.hpp"
#include "controller/kinematics/inverse_kinematics.hpp"
#include "tools/testing/allocation_counter.hpp"

namespace zenith::ctl {
namespace {

// Hinges 0.2 mm and an upper axis 0.1° off, an encoder zero 0.02° off, the reflector 0.05°.
FullGeometryParams as_built() {
  FullGeometryParams p = nominal_full_geometry(kDefaultMountGeometry);
  p.legs[0].lower_hinge_m += Vec3(2e-4, -1e-4, 0.5e-4);
  p.legs[1].upper_hinge_m += Vec3(-1e-4, 2e-4, 1e-4);
  p.legs[2].upper_axis += Vec3(0.0, 0.0, deg_to_rad(0.1));
  p.legs[1].beta_zero_offset_rad = deg_to_rad(0.02);
  p.boresight_offset_rad = Vec2(deg_to_rad(0.05), deg_to_rad(-0.03));
  return p;
}

// Readings of the mount as built at the pose the nominal IK's α gives it, received at the SYNC.
ControlInputs readings(const FullGeometry& g, const Pointing& p, std::int64_t sync_ns,
                       Vec3& true_boresight) {
  ControlInputs in;
  in.sync_ns = sync_ns;
  EXPECT_EQ(solve_ik(kDefaultMountGeometry, {}, p, in.alpha_actual_rad), KinStatus::kOk);
  in.alpha_actual_valid = true;
  PlatformPose warm;
  EXPECT_EQ(
      patent_pose(kDefaultMountGeometry, FullGeometry(nominal_full_geometry(kDefaultMountGeometry)),
                  in.alpha_actual_rad, warm),
      KinStatus::kOk);
  PoseSolution pose;
  EXPECT_EQ(pose_from_alpha(g, in.alpha_actual_rad, warm, {}, pose), KinStatus::kOk);
  const JointAngles beta = beta_readings(g, in.alpha_actual_rad, pose.pose);
  for (int i = 0; i < 3; ++i) {
    // Sampled at the SYNC (received beta_latency_ns later): nothing to extrapolate.
    in.beta[i] = {beta[i], sync_ns + 600'000, true};
  }
  true_boresight = rf_boresight(g, pose.pose);
  return in;
}

TEST(CalibratedEstimate, IsThePoseOfTheMountAsBuiltWhereThePatentMissesIt) {
  ControlConfig calibrated;
  calibrated.calibrated_geometry = as_built();
  const FullGeometry g(*calibrated.calibrated_geometry);
  ControlLaw law(calibrated), patent_law(ControlConfig{});
  Vec3 truth;
  ControlInputs in = readings(g, {1.0, 0.8}, 0, truth);
  law.reset(in);
  patent_law.reset(in);
  // A slow sweep: each cycle's pose is solved from the last one's.
  std::vector<ControlInputs> sweep;
  std::vector<Vec3> truths;
  for (int k = 1; k <= 50; ++k) {
    sweep.push_back(readings(g, {1.0 + 1e-4 * k, 0.8 - 5e-5 * k}, k * 10'000'000, truth));
    truths.push_back(truth);
  }
  ControlOutputs out, patent_out;
  for (std::size_t k = 0; k < sweep.size(); ++k) {
    const long before = zenith::testing::allocation_count();
    law.step(sweep[k], out);
    EXPECT_EQ(zenith::testing::allocation_count(), before);
    patent_law.step(sweep[k], patent_out);
    ASSERT_FALSE(out.flags.estimate_invalid);
    EXPECT_FALSE(out.flags.estimate_fallback);
    EXPECT_LT(great_circle_rad(out.beta_estimate, truths[k]), 1e-9);
    EXPECT_GT(great_circle_rad(patent_out.beta_estimate, truths[k]), deg_to_rad(0.02));
  }
}

// The drives' targets: the mount as built, put at them, points the RF axis where the law aimed
// it (the calibrated joint loop's premise); the patent's closed form alone misses by the mount's
// errors.
TEST(CalibratedEstimate, TheTargetsPointTheMountAsBuiltWhereAimed) {
  ControlConfig calibrated;
  calibrated.calibrated_geometry = as_built();
  const FullGeometry g(*calibrated.calibrated_geometry);
  ControlLaw law(calibrated);
  Vec3 truth;
  law.reset(readings(g, {1.0, 0.8}, 0, truth));
  int checked = 0;
  for (int k = 1; k <= 50; ++k) {
    ControlOutputs out;
    const long before = zenith::testing::allocation_count();
    law.step(readings(g, {1.0 + 1e-4 * k, 0.8 - 5e-5 * k}, k * 10'000'000, truth), out);
    EXPECT_EQ(zenith::testing::allocation_count(), before);
    ASSERT_EQ(out.ik_status, KinStatus::kOk);
    if (out.flags.target_limited()) continue;  // held back: not the inverse's answer
    PlatformPose warm;
    ASSERT_EQ(patent_pose(kDefaultMountGeometry, g, out.target_rad, warm), KinStatus::kOk);
    PoseSolution at_targets;
    ASSERT_EQ(pose_from_alpha(g, out.target_rad, warm, {}, at_targets), KinStatus::kOk);
    // Two corrections of the aim: what is left is of the order of the errors cubed (0.2 µrad).
    EXPECT_LT(great_circle_rad(rf_boresight(g, at_targets.pose), out.target_boresight), 1e-6);
    JointAngles nominal{};
    ASSERT_EQ(
        solve_ik(kDefaultMountGeometry, {}, pointing_from_boresight(out.target_boresight), nominal),
        KinStatus::kOk);
    PoseSolution at_nominal;
    ASSERT_EQ(pose_from_alpha(g, nominal, warm, {}, at_nominal), KinStatus::kOk);
    EXPECT_GT(great_circle_rad(rf_boresight(g, at_nominal.pose), out.target_boresight),
              deg_to_rad(0.02));
    ++checked;
  }
  EXPECT_GE(checked, 10);  // the rest were held back by the limiter
}

TEST(CalibratedEstimate, ACalibrationOfTheNominalMountChangesNothing) {
  ControlConfig plain;
  ControlConfig calibrated;
  calibrated.calibrated_geometry = nominal_full_geometry(kDefaultMountGeometry);
  SimpleMountModel model_a{SimpleMountModelParams{}}, model_b{SimpleMountModelParams{}};
  JointAngles start{};
  ASSERT_EQ(solve_ik(plain.geometry, plain.workspace, {1.0, 0.8}, start), KinStatus::kOk);
  for (SimpleMountModel* m : {&model_a, &model_b}) {
    m->reset(start, -2 * plain.cycle_ns);
    m->sync(-plain.cycle_ns);
  }
  MountReadings ra = model_a.sync(0), rb = model_b.sync(0);
  ControlLaw a(plain), b(calibrated);
  a.reset({ra.sync_ns, ra.beta, ra.alpha_actual_rad, true});
  b.reset({rb.sync_ns, rb.beta, rb.alpha_actual_rad, true});
  ControlOutputs oa, ob;
  for (int k = 1; k <= 300; ++k) {
    ra = model_a.sync(k * plain.cycle_ns);
    rb = model_b.sync(k * plain.cycle_ns);
    ControlInputs ia{ra.sync_ns, ra.beta, ra.alpha_actual_rad, true};
    ControlInputs ib{rb.sync_ns, rb.beta, rb.alpha_actual_rad, true};
    ia.reference_offset_rad = ib.reference_offset_rad = Vec2(deg_to_rad(0.1), 0.0);
    a.step(ia, oa);
    b.step(ib, ob);
    model_a.set_targets(oa.target_rad);
    model_b.set_targets(ob.target_rad);
    EXPECT_LT(great_circle_rad(oa.beta_estimate, ob.beta_estimate), 1e-12);
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(oa.target_rad[j], ob.target_rad[j], 1e-11);
  }
}

TEST(CalibratedEstimate, AnUnusableCalibrationIsRefusedByTheConfig) {
  ControlConfig c;
  c.calibrated_geometry = nominal_full_geometry(kDefaultMountGeometry);
  c.calibrated_geometry->legs[2].upper_link_m = 0.0;
  EXPECT_EQ(validate(c), "calibration.legs[2].upper_link_m: expected > 0 m");
  EXPECT_THROW(ControlLaw{c}, std::invalid_argument);
}

}  // namespace
}  // namespace zenith::ctl
