// Independent reference constructions for the plant kinematics tests: the patent's closed-form
// mirror solution and ideal inverse kinematics (DESIGN.md §2), written here from the formulas and
// not from the library, so that the tests check the library against the maths.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <numbers>

namespace zenith::plant::test {

inline constexpr double kDeg = std::numbers::pi / 180.0;

inline Eigen::Vector3d e_of(int i) {
  const double theta = 2.0 * std::numbers::pi * i / 3.0;
  return {std::cos(theta), std::sin(theta), 0.0};
}

/// G_i = R e_i + L(-cos(alpha) e_i + sin(alpha) z) (patent, base frame).
inline Eigen::Vector3d patent_lower_joint(double r_m, double l_m, int i, double alpha_rad) {
  return r_m * e_of(i) +
         l_m * (-std::cos(alpha_rad) * e_of(i) + std::sin(alpha_rad) * Eigen::Vector3d::UnitZ());
}

/// The mirror solution of the nominal mechanism: the plane through G_1..3 (unit normal n with
/// n.z > 0 at signed distance d from O), C = 2 d n (O reflected), boresight Z = 2(n.z) n - z.
struct Mirror {
  Eigen::Vector3d n;
  double d_m;
  Eigen::Vector3d centre_m;
  Eigen::Vector3d boresight;
  Eigen::Matrix3d rotation;  // columns X, Y, Z of the upper frame: reflected x, y and -z
};

inline Mirror mirror_from_points(const std::array<Eigen::Vector3d, 3>& g) {
  Mirror m;
  m.n = (g[1] - g[0]).cross(g[2] - g[0]).normalized();
  if (m.n.z() < 0.0) m.n = -m.n;
  m.d_m = m.n.dot(g[0]);
  m.centre_m = 2.0 * m.d_m * m.n;
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  m.boresight = 2.0 * m.n.dot(z) * m.n - z;
  const auto reflect = [&](const Eigen::Vector3d& v) -> Eigen::Vector3d {
    return v - 2.0 * m.n.dot(v) * m.n;
  };
  m.rotation.col(0) = reflect(Eigen::Vector3d::UnitX());
  m.rotation.col(1) = reflect(Eigen::Vector3d::UnitY());
  m.rotation.col(2) = -reflect(z);
  return m;
}

inline Mirror nominal_mirror(double r_m, double l_m, const std::array<double, 3>& alpha_rad) {
  return mirror_from_points({patent_lower_joint(r_m, l_m, 0, alpha_rad[0]),
                             patent_lower_joint(r_m, l_m, 1, alpha_rad[1]),
                             patent_lower_joint(r_m, l_m, 2, alpha_rad[2])});
}

/// Ideal IK with H held constant (DESIGN.md §2): boresight at zenith angle gamma, azimuth az.
inline std::array<double, 3> ideal_ik(double r_m, double l_m, double h_m, double zenith_rad,
                                      double azimuth_rad) {
  const Eigen::Vector3d n(std::sin(zenith_rad / 2) * std::cos(azimuth_rad),
                          std::sin(zenith_rad / 2) * std::sin(azimuth_rad),
                          std::cos(zenith_rad / 2));
  std::array<double, 3> alpha{};
  for (int i = 0; i < 3; ++i) {
    const double a = -l_m * n.dot(e_of(i));
    const double b = l_m * n.z();
    const double d = h_m / 2 - r_m * n.dot(e_of(i));
    alpha[static_cast<std::size_t>(i)] = std::atan2(b, a) - std::acos(d / std::hypot(a, b));
  }
  return alpha;
}

/// Angle between two directions, rad.
inline double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace zenith::plant::test
