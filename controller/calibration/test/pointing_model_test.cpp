#include "controller/calibration/pointing_model.hpp"

#include <gtest/gtest.h>

#include <set>

#include "controller/kinematics/estimator.hpp"
#include "controller/kinematics/inverse_kinematics.hpp"

namespace zenith::ctl::calibration {
namespace {

constexpr MountGeometry kNominal = kDefaultMountGeometry;

TEST(PointingModel, EveryParameterHasItsOwnNameAndIsFoundByIt) {
  const auto all = parameters();
  ASSERT_EQ(all.size(), static_cast<std::size_t>(kParameterCount));
  std::set<std::string> names;
  for (std::size_t k = 0; k < all.size(); ++k) {
    EXPECT_TRUE(names.insert(all[k].name).second) << all[k].name;
    EXPECT_EQ(parameter_index(all[k].name), static_cast<int>(k));
    EXPECT_GT(all[k].scale, 0.0);
  }
  EXPECT_EQ(all[12].name, "legs[0].beta_zero_offset_rad");
  EXPECT_EQ(all[kParameterCount - 3].name, "alignment.heading_rad");
  EXPECT_FALSE(parameter_index("legs[3].lower_link_m"));
}

TEST(PointingModel, TheNominalModelOnALevelSiteIsThePatentsEstimate) {
  const PointingModel m = nominal_model(kNominal);
  JointAngles alpha{};
  ASSERT_EQ(solve_ik(kNominal, {}, {0.7, 0.9}, alpha), KinStatus::kOk);
  PointingEstimate patent;
  ASSERT_EQ(estimate_pointing(kNominal, alpha, patent), KinStatus::kOk);
  const auto b = site_boresight(m, kNominal, alpha);
  ASSERT_TRUE(b);
  EXPECT_LT(great_circle_rad(*b, site_from_mount_rotation({}) * patent.boresight), 1e-12);
}

TEST(PointingModel, EachParameterMovesWhatItNames) {
  const PointingModel m = nominal_model(kNominal);
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(kParameterCount);
  delta(*parameter_index("legs[2].upper_link_m")) = 1e-4;
  delta(*parameter_index("legs[0].beta_zero_offset_rad")) = 2e-3;
  delta(*parameter_index("boresight_offset_rad.y")) = 1e-3;
  delta(*parameter_index("alignment.heading_rad")) = 5e-3;
  const PointingModel moved_model = moved(m, delta);
  EXPECT_DOUBLE_EQ(moved_model.geometry.legs[2].upper_link_m,
                   m.geometry.legs[2].upper_link_m + 1e-4);
  EXPECT_DOUBLE_EQ(moved_model.geometry.legs[0].beta_zero_offset_rad, 2e-3);
  EXPECT_DOUBLE_EQ(moved_model.geometry.boresight_offset_rad.y(), 1e-3);
  EXPECT_DOUBLE_EQ(moved_model.alignment.heading_rad, 5e-3);
  // A tilt turns the axis by its angle and keeps it a unit vector.
  delta.setZero();
  delta(*parameter_index("legs[1].lower_axis.tilt_normal_rad")) = 1e-3;
  const PointingModel tilted = moved(m, delta);
  EXPECT_NEAR(std::acos(tilted.geometry.legs[1].lower_axis.dot(m.geometry.legs[1].lower_axis)),
              1e-3, 1e-9);
  EXPECT_NEAR(tilted.geometry.legs[1].lower_axis.norm(), 1.0, 1e-15);
}

}  // namespace
}  // namespace zenith::ctl::calibration
