// Least-squares fits of the beacon level against the measured boresight position, accumulated
// sample by sample (no storage, no allocation) and solved at the end of a scan period.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "controller/kinematics/boresight.hpp"

namespace zenith::ctl::tracking {

/// y = c0 + g·s over 2D positions s (conical scan): the normal equations of [1, s_x, s_y].
class PlaneFit {
 public:
  void clear() noexcept { *this = PlaneFit{}; }
  void add(const Vec2& s, double y) noexcept;
  std::size_t count() const noexcept { return count_; }
  /// g, or nullopt when the positions do not span the plane (fewer than 3, or on a line).
  std::optional<Vec2> slope() const noexcept;

 private:
  Eigen::Matrix3d normal_ = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs_ = Eigen::Vector3d::Zero();
  std::size_t count_ = 0;
};

/// y = p0 + p1 x + p2 x² over 1D positions (cross scan).
class ParabolaFit {
 public:
  void clear() noexcept { *this = ParabolaFit{}; }
  void add(double x, double y) noexcept;
  std::size_t count() const noexcept { return count_; }
  /// The vertex −p1 / (2 p2) when the parabola opens downwards; nullopt otherwise.
  std::optional<double> peak() const noexcept;

 private:
  Eigen::Matrix3d normal_ = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs_ = Eigen::Vector3d::Zero();
  std::size_t count_ = 0;
};

}  // namespace zenith::ctl::tracking
