#include "controller/calibration/pointing_model.hpp"

#include <fmt/format.h>
#include <Eigen/Geometry>
#include <vector>

#include "controller/kinematics/full_pose_solver.hpp"
#include "controller/kinematics/leg_geometry.hpp"

namespace zenith::ctl::calibration {
namespace {

// Typical sizes: what a machined and assembled mount of this size is off by.
constexpr double kPositionScale_m = 1e-4;
constexpr double kAngleScale_rad = 1e-3;

std::vector<ParameterInfo> make_catalogue() {
  std::vector<ParameterInfo> out;
  const auto add = [&out](std::string name, bool metres) {
    out.push_back(
        {std::move(name), metres ? "m" : "rad", metres ? kPositionScale_m : kAngleScale_rad});
  };
  for (int i = 0; i < 3; ++i) {
    for (const char* point : {"lower_hinge_m", "upper_hinge_m"}) {
      for (const char* axis : {"x", "y", "z"})
        add(fmt::format("legs[{}].{}.{}", i, point, axis), true);
    }
    for (const char* axis : {"lower_axis", "upper_axis"}) {
      add(fmt::format("legs[{}].{}.tilt_radial_rad", i, axis), false);
      add(fmt::format("legs[{}].{}.tilt_normal_rad", i, axis), false);
    }
    add(fmt::format("legs[{}].lower_link_m", i), true);
    add(fmt::format("legs[{}].upper_link_m", i), true);
    add(fmt::format("legs[{}].beta_zero_offset_rad", i), false);
  }
  add("boresight_offset_rad.x", false);
  add("boresight_offset_rad.y", false);
  add("alignment.heading_rad", false);
  add("alignment.tilt_about_x_rad", false);
  add("alignment.tilt_about_y_rad", false);
  return out;
}

// An axis turned by `radial` about the leg's radial direction, then by `normal` about z.
Vec3 tilted(const Vec3& axis, int leg, double radial, double normal) {
  const Vec3& e = leg::kHingeDirections[leg];
  return Eigen::AngleAxisd(radial, e) * (Eigen::AngleAxisd(normal, Vec3::UnitZ()) * axis);
}

}  // namespace

PointingModel nominal_model(const MountGeometry& g, const MountAlignment& alignment) {
  return {nominal_full_geometry(g), alignment};
}

std::span<const ParameterInfo> parameters() {
  static const std::vector<ParameterInfo> catalogue = make_catalogue();
  return catalogue;
}

std::optional<int> parameter_index(std::string_view name) {
  const auto all = parameters();
  for (std::size_t k = 0; k < all.size(); ++k) {
    if (all[k].name == name) return static_cast<int>(k);
  }
  return std::nullopt;
}

PointingModel moved(const PointingModel& base, const Eigen::Ref<const Eigen::VectorXd>& delta) {
  PointingModel m = base;
  for (int i = 0; i < 3; ++i) {
    const int k = i * kParametersPerLeg;
    FullLeg& leg = m.geometry.legs[i];
    leg.lower_hinge_m += delta.segment<3>(k);
    leg.upper_hinge_m += delta.segment<3>(k + 3);
    leg.lower_axis = tilted(leg.lower_axis, i, delta(k + 6), delta(k + 7));
    leg.upper_axis = tilted(leg.upper_axis, i, delta(k + 8), delta(k + 9));
    leg.lower_link_m += delta(k + 10);
    leg.upper_link_m += delta(k + 11);
    leg.beta_zero_offset_rad += delta(k + 12);
  }
  const int k = 3 * kParametersPerLeg;
  m.geometry.boresight_offset_rad += delta.segment<2>(k);
  m.alignment.heading_rad += delta(k + 2);
  m.alignment.tilt_about_x_rad += delta(k + 3);
  m.alignment.tilt_about_y_rad += delta(k + 4);
  return m;
}

std::optional<Vec3> site_boresight(const PointingModel& model, const MountGeometry& nominal,
                                   const JointAngles& beta_measured_rad) {
  const FullGeometry geometry(model.geometry);
  PlatformPose warm;
  if (patent_pose(nominal, geometry, beta_measured_rad, warm) != KinStatus::kOk)
    return std::nullopt;
  PoseSolution s;
  if (pose_from_beta(geometry, beta_measured_rad, warm, {}, s) != KinStatus::kOk)
    return std::nullopt;
  return site_from_mount_rotation(model.alignment) * rf_boresight(geometry, s.pose);
}

}  // namespace zenith::ctl::calibration
