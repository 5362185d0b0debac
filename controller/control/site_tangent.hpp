// A small tangent-plane offset at a mount-frame direction, as the site sees it: its components
// along the site's local azimuth and elevation axes there. The tracker's offsets are 2-vectors in
// the transported basis of boresight.hpp at the reference r (mount frame); on the sky they are
// cross-elevation and elevation. Both bases span the same tangent plane at r, so the map is a
// orthogonal map of the plane (lengths kept) and needs no small-angle assumption.
//
// At the site direction s = R r (R = site_from_mount_rotation), azimuth a clockwise from north
// and elevation e (site_frame.hpp), the unit axes in ENU are
//   xel = ∂s/∂a / |∂s/∂a| = (cos a, −sin a, 0)             (increasing azimuth)
//   el  = ∂s/∂e           = (−sin e sin a, −sin e cos a, cos e)
// At the site zenith, where azimuth is undefined, they are those of azimuth 0.
#pragma once

#include <Eigen/Core>

#include "controller/control/site_frame.hpp"

namespace zenith::ctl {

/// The site's local axes at a direction, rows xel and el (ENU unit vectors).
Eigen::Matrix<double, 2, 3> site_local_axes(const SitePointing& direction) noexcept;

/// The matrix taking a tangent offset at `mount_direction` (tangent_basis, rad) to its site
/// (cross-elevation, elevation) components, rad. Orthogonal with determinant −1: the site's
/// azimuth runs clockwise seen from above, so (xel, el) turns the other way about the outward
/// direction than the transported basis does.
Eigen::Matrix2d site_axes_from_mount_tangent(const MountAlignment& alignment,
                                             const Vec3& mount_direction) noexcept;

}  // namespace zenith::ctl
