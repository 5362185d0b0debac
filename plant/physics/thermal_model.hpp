// Thermal expansion of the mount from a temperature timeline: a uniform temperature and a
// sun-side gradient between the legs, against the reference temperature the mount was built and
// aligned at.
//
// The timeline's points give, from at_s on (seconds from the plant's start), the mean temperature
// of the mount and the gradient: the side at mount azimuth gradient_azimuth_deg (from x towards y)
// is gradient_c / 2 above the mean, the opposite side as much below it. Between points the
// temperature and the gradient vector gradient_c (cos az, sin az) are linear in time; before the
// first point and after the last they hold. Leg i (at theta_i = 0, 120, 240 deg) is at
//   T_i = uniform_c + gradient_c / 2 cos(theta_i - gradient_azimuth)
// and its links and hinge radii scale by 1 + expansion x (T_i - reference_c):
// link_expansion_per_k for both links, platform_expansion_per_k for its hinge points on both
// platforms (MechanismGeometry::thermally_expanded). A uniform temperature with the same
// coefficient everywhere scales the whole mechanism about O, which leaves every angle, and so the
// pointing, as it was; a gradient makes the warm legs longer and tilts the platform.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace zenith::plant {

struct ThermalPoint {
  double at_s = 0.0;
  double uniform_c = 20.0;            ///< mean temperature of the mount
  double gradient_c = 0.0;            ///< warm side minus cold side, >= 0
  double gradient_azimuth_deg = 0.0;  ///< mount azimuth of the warm side
};

struct ThermalParams {
  double reference_c = 20.0;                ///< built and aligned at this temperature
  double link_expansion_per_k = 12e-6;      ///< steel links (stiff enough: ComplianceParams)
  double platform_expansion_per_k = 23e-6;  ///< aluminium platforms
  /// The geometry follows the timeline at this period: temperatures change over minutes, and a
  /// second's change moves a joint by well under a nanometre, so updating every step would only
  /// cost time.
  std::int64_t update_period_ns = 1'000'000'000;
  std::vector<ThermalPoint> timeline{ThermalPoint{0.0, 25.0, 2.0, 0.0}};
};

/// The ranges validate() and the YAML reader accept.
struct ThermalLimits {
  double min_c = -60.0, max_c = 100.0;  ///< reference and uniform temperatures
  double max_gradient_c = 50.0;
  double max_expansion_per_k = 1e-4;
  std::size_t max_points = 64;
  std::int64_t min_update_period_ns = 1'000'000, max_update_period_ns = 100'000'000'000;
};
inline constexpr ThermalLimits kThermalLimits{};

/// Throws std::invalid_argument naming the field ("ThermalParams.<field>: ...").
void validate(const ThermalParams& params);

class ThermalModel {
 public:
  /// Throws std::invalid_argument for out-of-range parameters.
  explicit ThermalModel(const ThermalParams& params);

  /// False when nothing expands (no coefficient or no timeline): the geometry never changes.
  bool active() const noexcept { return active_; }
  std::int64_t update_period_ns() const noexcept { return params_.update_period_ns; }
  double reference_c() const noexcept { return params_.reference_c; }

  /// T_i at t (ns from the plant's start), deg C.
  std::array<double, 3> leg_temperatures_c(std::int64_t t_ns) const noexcept;
  /// 1 + expansion x (T_i - reference) for the links and for the hinge points.
  std::array<double, 3> link_factors(const std::array<double, 3>& leg_c) const noexcept;
  std::array<double, 3> platform_factors(const std::array<double, 3>& leg_c) const noexcept;

 private:
  ThermalParams params_;
  bool active_;
};

}  // namespace zenith::plant
