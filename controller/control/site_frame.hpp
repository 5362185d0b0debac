// Site frame ⇄ mount frame. Commands arrive in site azimuth/elevation; the control law works in
// the mount frame of conventions.hpp. Everything goes through unit vectors, so nothing here is
// singular at zenith (az/el are produced only at the very end, for display).
//
// Site frame: right-handed east-north-up (ENU). Site azimuth is clockwise from north seen from
// above (north 0, east π/2), elevation above the horizon:
//   s = (cos el sin az, cos el cos az, sin el)   (east, north, up).
// Mount frame: x towards lower joint 1, z up the mount's axis, and mount azimuth counter-clockwise
// from x seen from above (conventions.hpp). The mount heading h is the site azimuth of the
// mount's +x axis. On a level base the two azimuths therefore run in opposite senses:
//   site az = h − mount az   (mount +y, at mount az 90°, points to site az h − 90°),
// and mount x = (sin h, cos h, 0), mount y = (−cos h, sin h, 0), mount z = up, in ENU.
// Levelling tilt: the base is tilted by small rotations about the mount's own x and y axes,
// applied x first (R_level_mount = R_y(tilt_about_y) · R_x(tilt_about_x)). A positive
// tilt_about_y leans the mount's z axis towards its +x, a positive tilt_about_x towards its −y.
#pragma once

#include <Eigen/Core>

#include "controller/kinematics/boresight.hpp"

namespace zenith::ctl {

/// A direction in site azimuth (clockwise from north) and elevation (above the horizon).
struct SitePointing {
  double az_rad = 0.0;  ///< [0, 2π) on output, any finite value on input
  double el_rad = 0.0;
};

/// How the mount sits on the site.
struct MountAlignment {
  double heading_rad = 0.0;       ///< site azimuth of the mount's +x axis
  double tilt_about_x_rad = 0.0;  ///< levelling error about mount x (small)
  double tilt_about_y_rad = 0.0;  ///< levelling error about mount y (small)
};

using Mat3 = Eigen::Matrix3d;

/// Rotation taking mount-frame coordinates to site ENU coordinates.
Mat3 site_from_mount_rotation(const MountAlignment& alignment) noexcept;

/// ENU unit vector of a site pointing.
Vec3 site_vector_from_pointing(const SitePointing& pointing) noexcept;

/// Site pointing of an ENU unit vector; azimuth 0 at exactly the site zenith.
SitePointing site_pointing_from_vector(const Vec3& site_vector) noexcept;

/// Mount-frame boresight of a site pointing.
Vec3 mount_boresight_from_site(const MountAlignment& alignment,
                               const SitePointing& pointing) noexcept;

/// Site pointing of a mount-frame boresight.
SitePointing site_pointing_from_mount(const MountAlignment& alignment,
                                      const Vec3& mount_boresight) noexcept;

}  // namespace zenith::ctl
