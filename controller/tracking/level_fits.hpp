// Least-squares fits of the beacon level against the measured boresight position, accumulated
// sample by sample (no storage, no allocation) and solved at the end of a scan period. Each has a
// term linear in time besides: a level that ramps through the period (a fade coming or going)
// would otherwise project onto the scan's own motion as a false offset.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "controller/kinematics/boresight.hpp"

namespace zenith::ctl::tracking {

/// y = c0 + g·s + c1 t over 2D positions s (conical scan): the normal equations of
/// [1, s_x, s_y, t].
class PlaneFit {
 public:
  void clear() noexcept { *this = PlaneFit{}; }
  void add(const Vec2& s, double t_s, double y) noexcept;
  std::size_t count() const noexcept { return count_; }
  /// g, or nullopt when the positions and times do not span the model (fewer than 4 samples, or
  /// positions on a line).
  std::optional<Vec2> slope() const noexcept;

 private:
  Eigen::Matrix4d normal_ = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs_ = Eigen::Vector4d::Zero();
  std::size_t count_ = 0;
};

/// y = p0 + p1 x + p2 x² + p3 t over 1D positions (cross scan).
class ParabolaFit {
 public:
  void clear() noexcept { *this = ParabolaFit{}; }
  void add(double x, double t_s, double y) noexcept;
  std::size_t count() const noexcept { return count_; }
  /// The vertex −p1 / (2 p2) when the parabola opens downwards; nullopt otherwise.
  std::optional<double> peak() const noexcept;

 private:
  Eigen::Matrix4d normal_ = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs_ = Eigen::Vector4d::Zero();
  std::size_t count_ = 0;
};

}  // namespace zenith::ctl::tracking
