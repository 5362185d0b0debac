#include "controller/kinematics/full_geometry.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "controller/kinematics/leg_geometry.hpp"

namespace zenith::ctl {
namespace {

bool finite(const Vec3& v) noexcept { return v.allFinite(); }

// The zero direction of a joint angle: −e projected on the plane normal to the axis.
Vec3 zero_direction(const Vec3& hinge_direction, const Vec3& axis) noexcept {
  const Vec3 minus_e = -hinge_direction;
  return (minus_e - minus_e.dot(axis) * axis).normalized();
}

}  // namespace

FullGeometryParams nominal_full_geometry(const MountGeometry& g) noexcept {
  FullGeometryParams p;
  for (int i = 0; i < 3; ++i) {
    const Vec3& e = leg::kHingeDirections[i];
    FullLeg& leg = p.legs[i];
    leg.lower_hinge_m = g.hinge_radius_m * e;
    leg.lower_axis = Vec3::UnitZ().cross(e);
    leg.lower_link_m = g.link_length_m;
    leg.upper_hinge_m = g.hinge_radius_m * e;
    leg.upper_axis = Vec3::UnitZ().cross(e);
    leg.upper_link_m = g.link_length_m;
  }
  return p;
}

std::string validate(const FullGeometryParams& params) {
  for (int i = 0; i < 3; ++i) {
    const FullLeg& leg = params.legs[i];
    const Vec3& e = leg::kHingeDirections[i];
    const auto field = [i](const char* name) { return fmt::format("legs[{}].{}", i, name); };
    if (!finite(leg.lower_hinge_m)) return field("lower_hinge_m") + ": expected finite numbers";
    if (!finite(leg.upper_hinge_m)) return field("upper_hinge_m") + ": expected finite numbers";
    // An axis must be a direction, and not along the hinge direction (no zero direction then).
    for (const auto& [name, axis] :
         {std::pair{"lower_axis", leg.lower_axis}, std::pair{"upper_axis", leg.upper_axis}}) {
      if (!finite(axis) || axis.norm() < 1e-9) return field(name) + ": expected a direction";
      if (std::abs(axis.normalized().dot(e)) > 0.9) {
        return field(name) + ": expected an axis across the hinge direction (within 64° of it)";
      }
    }
    for (const auto& [name, length] : {std::pair{"lower_link_m", leg.lower_link_m},
                                       std::pair{"upper_link_m", leg.upper_link_m}}) {
      if (!(length > 0.0 && std::isfinite(length))) return field(name) + ": expected > 0 m";
    }
    if (!(std::abs(leg.beta_zero_offset_rad) <= kPi)) {
      return field("beta_zero_offset_rad") + ": expected within ±π";
    }
  }
  if (!(params.boresight_offset_rad.cwiseAbs().maxCoeff() <= 0.1)) {
    return "boresight_offset_rad: expected within ±0.1 rad on each axis";
  }
  return {};
}

FullGeometry::FullGeometry(const FullGeometryParams& params) : params_(params) {
  if (std::string problem = validate(params); !problem.empty()) {
    throw std::invalid_argument("FullGeometry: " + problem);
  }
  for (int i = 0; i < 3; ++i) {
    FullLeg& leg = params_.legs[i];
    leg.lower_axis.normalize();
    leg.upper_axis.normalize();
    const Vec3& e = leg::kHingeDirections[i];
    LegFrame& f = frames_[i];
    f.lower_u = zero_direction(e, leg.lower_axis);
    f.lower_w = leg.lower_axis.cross(f.lower_u);
    f.upper_u = zero_direction(e, leg.upper_axis);
    f.upper_w = f.upper_u.cross(leg.upper_axis);
  }
  const double ox = params_.boresight_offset_rad.x(), oy = params_.boresight_offset_rad.y();
  boresight_upper_ = Vec3(std::sin(oy), -std::sin(ox) * std::cos(oy), std::cos(ox) * std::cos(oy));
}

Vec3 FullGeometry::lower_middle_joint_m(int leg, double alpha_rad) const noexcept {
  const FullLeg& l = params_.legs[leg];
  const LegFrame& f = frames_[leg];
  return l.lower_hinge_m +
         l.lower_link_m * (std::cos(alpha_rad) * f.lower_u + std::sin(alpha_rad) * f.lower_w);
}

Vec3 FullGeometry::upper_middle_joint_m(int leg, double beta_measured_rad) const noexcept {
  const FullLeg& l = params_.legs[leg];
  const LegFrame& f = frames_[leg];
  const double beta = beta_measured_rad - l.beta_zero_offset_rad;
  return l.upper_hinge_m +
         l.upper_link_m * (std::cos(beta) * f.upper_u + std::sin(beta) * f.upper_w);
}

double FullGeometry::measured_beta_rad(int leg, const Vec3& point_upper_m) const noexcept {
  const LegFrame& f = frames_[leg];
  const Vec3 d = point_upper_m - params_.legs[leg].upper_hinge_m;
  return std::atan2(d.dot(f.upper_w), d.dot(f.upper_u)) + params_.legs[leg].beta_zero_offset_rad;
}

}  // namespace zenith::ctl
