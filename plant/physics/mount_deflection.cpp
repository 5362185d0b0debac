// Middle-joint offsets from clearance and link compliance (see the header).
#include "plant/physics/mount_deflection.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace zenith::plant {
namespace {

// K F for a link along unit n.
Eigen::Vector3d link_deflection(const Eigen::Vector3d& n, const Eigen::Vector3d& force,
                                const ComplianceParams& c) noexcept {
  return c.link_bending_m_per_N * force +
         (c.link_axial_m_per_N - c.link_bending_m_per_N) * n.dot(force) * n;
}

bool within(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

}  // namespace

LinkEndOffsets middle_joint_offsets_m(const MechanismGeometry& geometry,
                                      const JointAngles& alpha_rad,
                                      const MechanismLinearisation& linearisation,
                                      const std::array<Eigen::Vector3d, kNumLegs>& force_N,
                                      const std::array<double, kNumLegs>& clearance_m,
                                      double contact_force_N,
                                      const ComplianceParams& compliance) noexcept {
  LinkEndOffsets out = zero_vectors();
  for (int i = 0; i < kNumLegs; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Eigen::Vector3d& f = force_N[k];
    const Eigen::Vector3d lower = geometry.lower_link_frame_to_base(i, alpha_rad[k], {1, 0, 0});
    const Eigen::Vector3d upper = linearisation.leg_directions.row(2 * i).transpose().normalized();
    // The lower link's end moves with the force on it (-F); the rigid upper link's joint centre
    // sits where that end is, less the upper link's own deflection under +F, less the gap.
    const Eigen::Vector3d o =
        link_deflection(lower, -f, compliance) - link_deflection(upper, f, compliance) -
        clearance_m[k] / std::sqrt(f.squaredNorm() + contact_force_N * contact_force_N) * f;
    out[k] = geometry.base_to_lower_link_frame(i, alpha_rad[k], o);
  }
  return out;
}

void validate(const JointClearanceParams& c) {
  for (std::size_t i = 0; i < c.radial_m.size(); ++i) {
    if (!within(c.radial_m[i], 0.0, 1e-3)) {
      throw std::invalid_argument(
          fmt::format("JointClearanceParams.radial_m[{}]: must be in [0, 0.001]", i));
    }
  }
  if (!within(c.tolerance_m, 0.0, 1e-3)) {
    throw std::invalid_argument("JointClearanceParams.tolerance_m: must be in [0, 0.001]");
  }
  if (!within(c.contact_force_N, 1e-3, 1e3)) {
    throw std::invalid_argument("JointClearanceParams.contact_force_N: must be in [0.001, 1000]");
  }
}

void validate(const ComplianceParams& c) {
  if (!within(c.link_bending_m_per_N, 0.0, 1e-3)) {
    throw std::invalid_argument("ComplianceParams.link_bending_m_per_N: must be in [0, 0.001]");
  }
  if (!within(c.link_axial_m_per_N, 0.0, 1e-3)) {
    throw std::invalid_argument("ComplianceParams.link_axial_m_per_N: must be in [0, 0.001]");
  }
  if (!within(c.reflector_rad_per_Nm, 0.0, 1e-2)) {
    throw std::invalid_argument("ComplianceParams.reflector_rad_per_Nm: must be in [0, 0.01]");
  }
}

}  // namespace zenith::plant
