#include "tools/zenith_kin/workspace_analysis.hpp"

#include <algorithm>
#include <cmath>

#include "controller/kinematics/estimator.hpp"

namespace zenith::tools {
namespace {

using ctl::deg_to_rad;
using ctl::Vec3;

double hinge_clearance_m(const ctl::MountGeometry& g, const Vec3& n) {
  // Q_i is P_i mirrored in the mid-plane, so |P_i − Q_i| = 2 |n·P_i − H/2|.
  double clearance = 1e300;
  for (int leg = 0; leg < 3; ++leg) {
    const double theta = deg_to_rad(120.0 * leg);
    const double s = n.x() * std::cos(theta) + n.y() * std::sin(theta);
    clearance =
        std::min(clearance, 2.0 * std::abs(g.hinge_radius_m * s - 0.5 * g.platform_separation_m));
  }
  return clearance;
}

// Largest singular value of the estimator's Jacobian ∂e/∂β, by central differences.
double encoder_gain(const ctl::MountGeometry& g, const ctl::JointAngles& beta, const Vec3& b) {
  Eigen::Matrix<double, 2, 3> j;
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    ctl::JointAngles plus = beta, minus = beta;
    plus[k] += h;
    minus[k] -= h;
    ctl::PointingEstimate ep, em;
    if (ctl::estimate_pointing(g, plus, ep) != ctl::KinStatus::kOk ||
        ctl::estimate_pointing(g, minus, em) != ctl::KinStatus::kOk) {
      return INFINITY;
    }
    j.col(k) =
        (ctl::pointing_error_rad(b, ep.boresight) - ctl::pointing_error_rad(b, em.boresight)) /
        (2 * h);
  }
  const Eigen::Matrix2d jjt = j * j.transpose();
  const double tr = jjt.trace(), det = jjt.determinant();
  return std::sqrt(0.5 * (tr + std::sqrt(std::max(0.0, tr * tr - 4 * det))));
}

WorkspacePoint evaluate(const ctl::MountGeometry& g, const ctl::WorkspaceLimits& limits,
                        double az_deg, double el_deg) {
  WorkspacePoint p;
  p.az_deg = az_deg;
  p.el_deg = el_deg;
  const ctl::Pointing pointing{deg_to_rad(az_deg), deg_to_rad(el_deg)};
  ctl::JointAngles alpha{};
  p.status = ctl::solve_ik(g, limits, pointing, alpha);
  const Vec3 b = ctl::boresight_from_pointing(pointing);
  const Vec3 n = ctl::mid_plane_normal_from_boresight(b);
  p.reachable = ctl::ik_from_normal(g, n, alpha) == ctl::KinStatus::kOk;
  if (p.reachable) {
    p.margins = ctl::workspace_margins(g, n, alpha);
    p.hinge_clearance_m = hinge_clearance_m(g, n);
    p.encoder_gain = encoder_gain(g, alpha, b);
  }
  return p;
}

}  // namespace

std::vector<WorkspacePoint> map_workspace(const ctl::MountGeometry& g,
                                          const ctl::WorkspaceLimits& limits, double az_step_deg,
                                          double el_min_deg, double el_step_deg) {
  std::vector<WorkspacePoint> out;
  const int n_az = static_cast<int>(std::lround(360.0 / az_step_deg));
  const int n_el = static_cast<int>(std::lround((90.0 - el_min_deg) / el_step_deg));
  for (int i = 0; i <= n_el; ++i) {
    for (int k = 0; k < n_az; ++k) {
      out.push_back(evaluate(g, limits, k * az_step_deg, el_min_deg + i * el_step_deg));
    }
  }
  return out;
}

WorkspaceSummary summarise(const ctl::MountGeometry& g, const std::vector<WorkspacePoint>& map) {
  WorkspaceSummary s;
  s.all_reachable = true;
  s.min_leg_transmission = s.min_middle_radius_m = s.min_hinge_clearance_m = 1e300;
  s.min_forward_rcond = 1e300;
  for (const WorkspacePoint& p : map) {
    if (!p.reachable) {
      s.all_reachable = false;
      continue;
    }
    s.min_leg_transmission = std::min(s.min_leg_transmission, p.margins.min_leg_transmission());
    s.min_middle_radius_m = std::min(s.min_middle_radius_m, p.margins.min_middle_radius_m());
    s.max_condition = std::max(s.max_condition, p.margins.condition);
    s.min_forward_rcond = std::min(s.min_forward_rcond, p.margins.forward_rcond);
    s.min_hinge_clearance_m = std::min(s.min_hinge_clearance_m, p.hinge_clearance_m);
    s.max_encoder_gain = std::max(s.max_encoder_gain, p.encoder_gain);
  }
  s.score = s.all_reachable
                ? std::min({s.min_leg_transmission, s.min_middle_radius_m / g.link_length_m,
                            5.0 / s.max_condition, 10.0 * s.min_forward_rcond})
                : 0.0;
  return s;
}

std::vector<DesignCandidate> scan_designs(double link_length_m, double r_min, double r_max,
                                          double r_step, double h_min, double h_max, double h_step,
                                          double el_min_deg) {
  std::vector<DesignCandidate> out;
  const ctl::WorkspaceLimits no_limits{.min_elevation_rad = -ctl::kPi / 2,
                                       .min_leg_transmission = 0.0,
                                       .min_middle_radius_m = -1e9,
                                       .max_condition = 1e300,
                                       .min_forward_rcond = 0.0};
  for (double r = r_min; r <= r_max + 1e-9; r += r_step) {
    for (double h = h_min; h <= h_max + 1e-9; h += h_step) {
      const ctl::MountGeometry g{r * link_length_m, link_length_m, 2.0 * h * link_length_m};
      // The mount repeats every 120° in azimuth and is mirror-symmetric about each leg's
      // plane, so azimuths 0..60° cover every case.
      std::vector<WorkspacePoint> map;
      for (double el = el_min_deg; el <= 90.0 + 1e-9; el += 1.0) {
        for (double az = 0.0; az <= 60.0 + 1e-9; az += 3.0) {
          map.push_back(evaluate(g, no_limits, az, el));
        }
      }
      out.push_back({g, summarise(g, map)});
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const DesignCandidate& a, const DesignCandidate& b) {
    return a.summary.score > b.summary.score;
  });
  return out;
}

}  // namespace zenith::tools
