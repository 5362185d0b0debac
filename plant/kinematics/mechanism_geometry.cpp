// Construction and validation of the plant's mechanism geometry (see the header for the maths).
#include "plant/kinematics/mechanism_geometry.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

namespace zenith::plant {
namespace {

const Eigen::Vector3d kUp = Eigen::Vector3d::UnitZ();

// Smallest admissible |projection of -e_i on the plane normal to the axis|; below it the axis is
// (nearly) radial and the joint-angle zero direction is undefined.
constexpr double kMinZeroDirProjection = 1e-3;

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

// Zero direction: -radial projected on the plane normal to the axis, normalised.
Eigen::Vector3d zero_direction(int leg, const Eigen::Vector3d& axis, const char* side) {
  const Eigen::Vector3d inward = -radial_dir(leg);
  const Eigen::Vector3d proj = inward - inward.dot(axis) * axis;
  const double norm = proj.norm();
  if (!(norm > kMinZeroDirProjection)) {
    throw std::invalid_argument(fmt::format(
        "leg {}: {} axis is (nearly) radial, joint-angle zero direction undefined", leg + 1, side));
  }
  return proj / norm;
}

void check_leg(int i, const LegGeometry& leg) {
  if (!finite(leg.lower_hinge_m) || !finite(leg.upper_hinge_m) || !finite(leg.lower_axis) ||
      !finite(leg.upper_axis) || !std::isfinite(leg.lower_link_m) ||
      !std::isfinite(leg.upper_link_m)) {
    throw std::invalid_argument(fmt::format("leg {}: non-finite geometry value", i + 1));
  }
  if (!(leg.lower_link_m > 0.0) || !(leg.upper_link_m > 0.0)) {
    throw std::invalid_argument(
        fmt::format("leg {}: link lengths must be positive (got {} m, {} m)", i + 1,
                    leg.lower_link_m, leg.upper_link_m));
  }
  if (!(leg.lower_axis.norm() > 1e-9) || !(leg.upper_axis.norm() > 1e-9)) {
    throw std::invalid_argument(fmt::format("leg {}: zero-length joint axis", i + 1));
  }
}

}  // namespace

Eigen::Vector3d radial_dir(int i) noexcept {
  const double theta = nominal::kHingeAngles_rad[static_cast<std::size_t>(i)];
  return {std::cos(theta), std::sin(theta), 0.0};
}

MechanismGeometry::MechanismGeometry() : MechanismGeometry(nominal()) {}

MechanismGeometry MechanismGeometry::nominal(double hinge_radius_m, double link_length_m) {
  return with_errors(GeometryErrors{}, hinge_radius_m, link_length_m);
}

MechanismGeometry MechanismGeometry::with_errors(const GeometryErrors& errors,
                                                 double hinge_radius_m, double link_length_m) {
  if (!(hinge_radius_m > 0.0) || !(link_length_m > 0.0) || !std::isfinite(hinge_radius_m) ||
      !std::isfinite(link_length_m)) {
    throw std::invalid_argument(
        fmt::format("nominal hinge radius and link length must be positive and finite (got {} m, "
                    "{} m)",
                    hinge_radius_m, link_length_m));
  }
  const double r_lower_m = hinge_radius_m + errors.lower_hinge_radius_error_m;
  const double r_upper_m = hinge_radius_m + errors.upper_hinge_radius_error_m;
  if (!(r_lower_m > 0.0) || !(r_upper_m > 0.0)) {
    throw std::invalid_argument(fmt::format(
        "hinge radii must stay positive (lower {} m, upper {} m)", r_lower_m, r_upper_m));
  }
  std::array<LegGeometry, kNumLegs> legs{};
  for (int i = 0; i < kNumLegs; ++i) {
    const LegErrors& e = errors.legs[static_cast<std::size_t>(i)];
    const Eigen::Vector3d radial = radial_dir(i);
    const Eigen::Vector3d tangent = kUp.cross(radial);
    const auto tilt = [&](const Eigen::Vector2d& t) -> Eigen::Vector3d {
      return Eigen::AngleAxisd(t[0], radial) * (Eigen::AngleAxisd(t[1], kUp) * tangent);
    };
    LegGeometry& leg = legs[static_cast<std::size_t>(i)];
    leg.lower_hinge_m = r_lower_m * radial + e.lower_hinge_offset_m;
    leg.lower_axis = tilt(e.lower_axis_tilt_rad);
    leg.lower_link_m = link_length_m + e.lower_link_error_m;
    // Upper-frame quantities use the same numbers (E_i, Z) in upper coordinates.
    leg.upper_hinge_m = r_upper_m * radial + e.upper_hinge_offset_m;
    leg.upper_axis = tilt(e.upper_axis_tilt_rad);
    leg.upper_link_m = link_length_m + e.upper_link_error_m;
  }
  return MechanismGeometry(legs, errors.boresight_offset_rad, hinge_radius_m, link_length_m);
}

MechanismGeometry::MechanismGeometry(const std::array<LegGeometry, kNumLegs>& legs,
                                     const Eigen::Vector2d& boresight_offset_rad,
                                     double nominal_hinge_radius_m, double nominal_link_length_m)
    : legs_(legs),
      frames_{},
      boresight_offset_rad_(boresight_offset_rad),
      boresight_upper_(Eigen::Vector3d::UnitZ()),
      nominal_hinge_radius_m_(nominal_hinge_radius_m),
      nominal_link_length_m_(nominal_link_length_m) {
  if (!(nominal_hinge_radius_m > 0.0) || !(nominal_link_length_m > 0.0) ||
      !std::isfinite(nominal_hinge_radius_m) || !std::isfinite(nominal_link_length_m)) {
    throw std::invalid_argument("nominal hinge radius and link length must be positive and finite");
  }
  if (!boresight_offset_rad.allFinite()) {
    throw std::invalid_argument("non-finite boresight offset");
  }
  for (int i = 0; i < kNumLegs; ++i) {
    LegGeometry& leg = legs_[static_cast<std::size_t>(i)];
    check_leg(i, leg);
    leg.lower_axis.normalize();
    leg.upper_axis.normalize();
    LegFrame& f = frames_[static_cast<std::size_t>(i)];
    f.lower_u = zero_direction(i, leg.lower_axis, "lower");
    f.lower_w = leg.lower_axis.cross(f.lower_u);
    f.upper_u = zero_direction(i, leg.upper_axis, "upper");
    f.upper_w = f.upper_u.cross(leg.upper_axis);
  }
  boresight_upper_ = Eigen::AngleAxisd(boresight_offset_rad[0], Eigen::Vector3d::UnitX()) *
                     (Eigen::AngleAxisd(boresight_offset_rad[1], Eigen::Vector3d::UnitY()) *
                      Eigen::Vector3d::UnitZ());
}

Eigen::Vector3d MechanismGeometry::lower_middle_joint_m(int i, double alpha_rad) const noexcept {
  const LegFrame& f = frame(i);
  const Eigen::Vector3d& o = link_end_offsets_[static_cast<std::size_t>(i)];
  const double c = std::cos(alpha_rad);
  const double s = std::sin(alpha_rad);
  const double along = leg(i).lower_link_m + o.x();
  return leg(i).lower_hinge_m + (along * c - o.y() * s) * f.lower_u +
         (along * s + o.y() * c) * f.lower_w + o.z() * leg(i).lower_axis;
}

Eigen::Vector3d MechanismGeometry::lower_middle_joint_rate_m(int i,
                                                             double alpha_rad) const noexcept {
  const LegFrame& f = frame(i);
  const Eigen::Vector3d& o = link_end_offsets_[static_cast<std::size_t>(i)];
  const double c = std::cos(alpha_rad);
  const double s = std::sin(alpha_rad);
  const double along = leg(i).lower_link_m + o.x();
  return (-along * s - o.y() * c) * f.lower_u + (along * c - o.y() * s) * f.lower_w;
}

Eigen::Vector3d MechanismGeometry::lower_link_frame_to_base(
    int i, double alpha_rad, const Eigen::Vector3d& v_link) const noexcept {
  const LegFrame& f = frame(i);
  const double c = std::cos(alpha_rad);
  const double s = std::sin(alpha_rad);
  return (v_link.x() * c - v_link.y() * s) * f.lower_u +
         (v_link.x() * s + v_link.y() * c) * f.lower_w + v_link.z() * leg(i).lower_axis;
}

Eigen::Vector3d MechanismGeometry::base_to_lower_link_frame(
    int i, double alpha_rad, const Eigen::Vector3d& v_base) const noexcept {
  const LegFrame& f = frame(i);
  const double c = std::cos(alpha_rad);
  const double s = std::sin(alpha_rad);
  const double u = v_base.dot(f.lower_u);
  const double w = v_base.dot(f.lower_w);
  return {u * c + w * s, -u * s + w * c, v_base.dot(leg(i).lower_axis)};
}

MechanismGeometry MechanismGeometry::thermally_expanded(
    const std::array<double, kNumLegs>& link_factor,
    const std::array<double, kNumLegs>& platform_factor) const noexcept {
  MechanismGeometry out = *this;
  for (std::size_t i = 0; i < out.legs_.size(); ++i) {
    LegGeometry& leg = out.legs_[i];
    leg.lower_hinge_m *= platform_factor[i];
    leg.upper_hinge_m *= platform_factor[i];
    leg.lower_link_m *= link_factor[i];
    leg.upper_link_m *= link_factor[i];
  }
  return out;
}

Eigen::Vector3d MechanismGeometry::upper_middle_joint_m(int i, double beta_rad) const noexcept {
  const LegFrame& f = frame(i);
  return leg(i).upper_hinge_m +
         leg(i).upper_link_m * (std::cos(beta_rad) * f.upper_u + std::sin(beta_rad) * f.upper_w);
}

double MechanismGeometry::lower_joint_angle_rad(
    int i, const Eigen::Vector3d& point_base_m) const noexcept {
  const Eigen::Vector3d v = point_base_m - leg(i).lower_hinge_m;
  return std::atan2(v.dot(frame(i).lower_w), v.dot(frame(i).lower_u));
}

double MechanismGeometry::upper_joint_angle_rad(
    int i, const Eigen::Vector3d& point_upper_m) const noexcept {
  const Eigen::Vector3d v = point_upper_m - leg(i).upper_hinge_m;
  return std::atan2(v.dot(frame(i).upper_w), v.dot(frame(i).upper_u));
}

}  // namespace zenith::plant
