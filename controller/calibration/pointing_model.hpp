// What a calibration identifies: the mount as built (full_geometry.hpp) and how it sits on its
// site (site_frame.hpp), as one model that maps the upper encoders' readings to the RF boresight
// in the site frame. The fit (calibration_fit.hpp) sees it as a catalogue of scalar parameters,
// each with a name (the reports' and calibration.yaml's), a unit and a typical size.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>

#include "controller/control/site_frame.hpp"
#include "controller/kinematics/full_geometry.hpp"
#include "controller/kinematics/mount_geometry.hpp"

namespace zenith::ctl::calibration {

struct PointingModel {
  FullGeometryParams geometry;
  MountAlignment alignment;
};

/// The nominal mechanism of `g` on a site with `alignment`.
PointingModel nominal_model(const MountGeometry& g, const MountAlignment& alignment = {});

struct ParameterInfo {
  std::string name;  ///< "legs[1].upper_hinge_m.z", "alignment.heading_rad", ...
  std::string unit;  ///< "m" or "rad"
  double scale;      ///< its typical size: the fit works in units of it
};

/// Per leg: lower hinge x, y, z; upper hinge x, y, z; lower axis tilts about the radial direction
/// and about the platform normal; the same for the upper axis; both link lengths; the upper
/// encoder's zero offset. Then the reflector's offset about X and Y, and the site alignment.
inline constexpr int kParametersPerLeg = 13;
inline constexpr int kParameterCount = 3 * kParametersPerLeg + 2 + 3;

/// The catalogue, in the order of every delta vector.
std::span<const ParameterInfo> parameters();
/// The index of a parameter by name; nullopt for an unknown name.
std::optional<int> parameter_index(std::string_view name);

/// `base` moved by `delta` (kParameterCount entries, each in its parameter's unit). Axis tilts
/// turn the axis about the leg's radial direction and about the platform normal.
PointingModel moved(const PointingModel& base, const Eigen::Ref<const Eigen::VectorXd>& delta);

/// The RF boresight in the site frame for the encoders' readings; nullopt when no pose closes.
/// Throws std::invalid_argument when the model's geometry is unusable.
std::optional<Vec3> site_boresight(const PointingModel& model, const MountGeometry& nominal,
                                   const JointAngles& beta_measured_rad);

}  // namespace zenith::ctl::calibration
