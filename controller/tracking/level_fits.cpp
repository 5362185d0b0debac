#include "controller/tracking/level_fits.hpp"

#include <Eigen/Cholesky>
#include <cmath>

namespace zenith::ctl::tracking {
namespace {

// Solves the normal equations when they are well conditioned enough to mean something.
std::optional<Eigen::Vector3d> solve(const Eigen::Matrix3d& normal, const Eigen::Vector3d& rhs,
                                     std::size_t count) noexcept {
  if (count < 3) return std::nullopt;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(normal);
  const auto d = ldlt.vectorD();
  const double largest = d.cwiseAbs().maxCoeff();
  if (ldlt.info() != Eigen::Success || !(d.minCoeff() > 1e-12 * largest)) return std::nullopt;
  return ldlt.solve(rhs);
}

}  // namespace

void PlaneFit::add(const Vec2& s, double y) noexcept {
  const Eigen::Vector3d row(1.0, s.x(), s.y());
  normal_.noalias() += row * row.transpose();
  rhs_ += y * row;
  ++count_;
}

std::optional<Vec2> PlaneFit::slope() const noexcept {
  const auto p = solve(normal_, rhs_, count_);
  if (!p) return std::nullopt;
  return Vec2((*p)(1), (*p)(2));
}

void ParabolaFit::add(double x, double y) noexcept {
  const Eigen::Vector3d row(1.0, x, x * x);
  normal_.noalias() += row * row.transpose();
  rhs_ += y * row;
  ++count_;
}

std::optional<double> ParabolaFit::peak() const noexcept {
  const auto p = solve(normal_, rhs_, count_);
  if (!p || !((*p)(2) < 0.0)) return std::nullopt;
  return -(*p)(1) / (2.0 * (*p)(2));
}

}  // namespace zenith::ctl::tracking
