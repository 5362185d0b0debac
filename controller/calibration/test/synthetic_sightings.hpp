// Sightings of a known mount: the nominal IK's α for each pointing, the pose the mount as built
// takes at that α, its encoders' readings and its true RF boresight on the site.
#pragma once

#include <random>
#include <stdexcept>
#include <vector>

#include "controller/calibration/calibration_fit.hpp"
#include "controller/kinematics/full_pose_solver.hpp"
#include "controller/kinematics/inverse_kinematics.hpp"

namespace zenith::ctl::calibration::testing {

inline Sighting sight(const PointingModel& truth, const MountGeometry& nominal,
                      const Pointing& mount_pointing) {
  JointAngles alpha{};
  if (solve_ik(nominal, {}, mount_pointing, alpha) != KinStatus::kOk) {
    throw std::invalid_argument("pointing outside the workspace");
  }
  const FullGeometry g(truth.geometry);
  PlatformPose warm;
  PoseSolution pose;
  if (patent_pose(nominal, FullGeometry(nominal_full_geometry(nominal)), alpha, warm) !=
          KinStatus::kOk ||
      pose_from_alpha(g, alpha, warm, {}, pose) != KinStatus::kOk) {
    throw std::invalid_argument("the mount as built closes no pose there");
  }
  Sighting s;
  s.beta_measured_rad = beta_readings(g, alpha, pose.pose);
  s.target_site = site_from_mount_rotation(truth.alignment) * rf_boresight(g, pose.pose);
  return s;
}

/// A grid over the workspace: `rings` elevations from 15° to 85°, `per_ring` azimuths each, plus
/// zenith; `noise_rad` of Gaussian error on each target's two tangent components.
inline std::vector<Sighting> workspace_sightings(const PointingModel& truth,
                                                 const MountGeometry& nominal, int rings,
                                                 int per_ring, double noise_rad = 0.0,
                                                 unsigned seed = 1) {
  std::vector<Sighting> out;
  out.push_back(sight(truth, nominal, {0.0, kPi / 2}));
  for (int r = 0; r < rings; ++r) {
    const double el = deg_to_rad(15.0 + 70.0 * r / std::max(1, rings - 1));
    for (int a = 0; a < per_ring; ++a) {
      out.push_back(sight(truth, nominal, {kTwoPi * (a + 0.5 * (r % 2)) / per_ring, el}));
    }
  }
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, noise_rad);
  if (noise_rad > 0.0) {
    for (Sighting& s : out) s.target_site = offset_boresight(s.target_site, Vec2(n(rng), n(rng)));
  }
  return out;
}

}  // namespace zenith::ctl::calibration::testing
