// What a trajectory gives the control law at one instant: the commanded boresight and its
// derivatives, the latter in the tangent basis at that boresight (boresight.hpp), so that they
// stay finite and continuous through zenith.
#pragma once

#include "controller/kinematics/boresight.hpp"

namespace zenith::ctl {

struct ReferenceSample {
  Vec3 boresight = Vec3::UnitZ();      ///< mount frame, unit
  Vec2 velocity_rad_s = Vec2::Zero();  ///< Tᵀ db/dt
  Vec2 accel_rad_s2 = Vec2::Zero();    ///< Tᵀ d²b/dt² (the tangential part)
};

/// Tangent-plane velocity and acceleration of b = c/|c| from the derivatives of an unnormalised
/// curve c(t) (c' and c'' per second): b' = P c'/|c| and
/// b'' = (P c'' − 2(b·c') b' − (b'·c') b)/|c|, P = I − b bᵀ, both then expressed in Tᵀ.
ReferenceSample normalised_reference(const Vec3& c, const Vec3& c_dot, const Vec3& c_ddot) noexcept;

}  // namespace zenith::ctl
