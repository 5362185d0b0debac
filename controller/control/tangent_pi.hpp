// The workspace loop's PI, on the 2-vector pointing error in the tangent plane at the commanded
// boresight. The error is actual − commanded (pointing_error_rad), so the correction opposes it:
//   u = I − kp·e,   I ← I − ki·dt·dz(e_f) − leak·dt·I,   |I| ≤ limit,
// with e_f the error through a first-order low-pass of time constant τ and dz the dead zone of
// half-width d, both chosen by the caller per cycle (τ = 0: no filter): dz(e) = e·max(0, |e| −
// d)/|e|. Anti-windup is conditional integration: update() proposes the next integrator, the caller
// commits it only when no limit held the targets back in that cycle, and the clamp bounds it in any
// case.
#pragma once

#include "controller/control/control_config.hpp"
#include "controller/kinematics/boresight.hpp"

namespace zenith::ctl {

class TangentPi {
 public:
  struct Update {
    Vec2 correction_rad = Vec2::Zero();      ///< u, computed with the proposed integrator
    Vec2 integrator_rad = Vec2::Zero();      ///< proposed next integrator (after the clamp)
    Vec2 filtered_error_rad = Vec2::Zero();  ///< proposed next filter state
    bool clamped = false;                    ///< the clamp bound the proposal
  };

  explicit TangentPi(const LoopGains& gains) noexcept : gains_(gains) {}

  Update update(const Vec2& error_rad, double dt_s, double deadzone_rad,
                double filter_s) const noexcept;
  /// Makes the proposal the state (the filter always advances, the integrator only when
  /// `integrate`).
  void commit(const Update& update, bool integrate) noexcept {
    filtered_error_rad_ = update.filtered_error_rad;
    if (integrate) integrator_rad_ = update.integrator_rad;
  }

  /// Bumpless start: chooses I so that u = `correction_rad` for the error `error_rad`.
  void initialise(const Vec2& correction_rad, const Vec2& error_rad) noexcept;
  void reset() noexcept {
    integrator_rad_.setZero();
    filtered_error_rad_.setZero();
  }

  const Vec2& integrator_rad() const noexcept { return integrator_rad_; }
  /// The correction with the integrator alone (no proportional term): what is held while the
  /// estimate is invalid.
  Vec2 held_correction_rad() const noexcept { return integrator_rad_; }

 private:
  LoopGains gains_;
  Vec2 integrator_rad_ = Vec2::Zero();
  Vec2 filtered_error_rad_ = Vec2::Zero();
};

}  // namespace zenith::ctl
