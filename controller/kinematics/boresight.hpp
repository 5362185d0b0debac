// Conversions between pointing (az, el), the boresight unit vector b and the mid-plane normal n,
// and the singularity-free pointing-error representation used by the control law.
//
// Azimuth and elevation are singular at zenith, which this mount is built to track through, so
// the control law never differences az/el. It works in the tangent plane of the sphere at the
// commanded boresight, with a basis (t_x, t_y) obtained by carrying the mount's x and y axes from
// zenith to b along the great circle (the minimal rotation taking z to b):
//   t_x = (1 − b_x²/(1+b_z), −b_x b_y/(1+b_z), −b_x)
//   t_y = (−b_x b_y/(1+b_z), 1 − b_y²/(1+b_z), −b_y)
// This basis is smooth everywhere except at nadir, far outside the workspace. A pointing error
// is the logarithm map Log_b_cmd(b_act) in that basis: its length is the exact great-circle
// angle between command and actual, its direction is continuous through zenith.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "controller/kinematics/conventions.hpp"

namespace zenith::ctl {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

/// Boresight unit vector of a pointing.
Vec3 boresight_from_pointing(const Pointing& pointing) noexcept;

/// Pointing of a unit boresight; azimuth 0 at exactly zenith. Precondition: |b| = 1.
Pointing pointing_from_boresight(const Vec3& boresight) noexcept;

/// Mid-plane normal n = (z + b)/|z + b| of the symmetric pose pointing along b.
Vec3 mid_plane_normal_from_boresight(const Vec3& boresight) noexcept;

/// Boresight b = 2(n·z)n − z of the symmetric pose with mid-plane normal n.
Vec3 boresight_from_mid_plane_normal(const Vec3& normal) noexcept;

/// Transported tangent basis (t_x, t_y) at b (see the file comment), as the columns of a 3×2.
Eigen::Matrix<double, 3, 2> tangent_basis(const Vec3& boresight) noexcept;

/// Pointing error: Log map of `actual` at `commanded`, in the tangent basis at `commanded`, rad.
/// Its norm is the great-circle angle from commanded to actual.
Vec2 pointing_error_rad(const Vec3& commanded, const Vec3& actual) noexcept;

/// Exp map: the boresight reached from `boresight` by the tangent displacement `offset_rad`
/// (in the tangent basis at `boresight`). Inverse of pointing_error_rad.
Vec3 offset_boresight(const Vec3& boresight, const Vec2& offset_rad) noexcept;

/// Great-circle angle between two unit vectors, rad (accurate at small angles).
double great_circle_rad(const Vec3& a, const Vec3& b) noexcept;

/// Tangent-plane velocity (rad/s, in the basis at the pointing) of a pointing moving with the
/// given azimuth and elevation rates. Finite at zenith when the az rate is finite.
Vec2 tangent_velocity_rad_s(const Pointing& pointing, double az_rate_rad_s,
                            double el_rate_rad_s) noexcept;

}  // namespace zenith::ctl
