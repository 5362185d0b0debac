#include "controller/control/site_tangent.hpp"

#include <cmath>

namespace zenith::ctl {

Eigen::Matrix<double, 2, 3> site_local_axes(const SitePointing& p) noexcept {
  const double sa = std::sin(p.az_rad), ca = std::cos(p.az_rad);
  const double se = std::sin(p.el_rad), ce = std::cos(p.el_rad);
  Eigen::Matrix<double, 2, 3> axes;  // rows: xel, el (ENU)
  axes << ca, -sa, 0.0,              //
      -se * sa, -se * ca, ce;
  return axes;
}

Eigen::Matrix2d site_axes_from_mount_tangent(const MountAlignment& alignment,
                                             const Vec3& mount_direction) noexcept {
  const Mat3 site_from_mount = site_from_mount_rotation(alignment);
  const Eigen::Matrix<double, 3, 2> tangent_site = site_from_mount * tangent_basis(mount_direction);
  const SitePointing p = site_pointing_from_vector(site_from_mount * mount_direction);
  return site_local_axes(p) * tangent_site;
}

}  // namespace zenith::ctl
