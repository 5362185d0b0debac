#include "controller/calibration/calibration_fit.hpp"
#include "controller/mutation/mutant.hpp"

#include <fmt/format.h>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "controller/kinematics/full_pose_solver.hpp"

namespace zenith::ctl::calibration {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Residuals of every sighting for a model: 2 rows each, the model's boresight against the target
// in the target's tangent plane.
VectorXd residuals(const PointingModel& model, const MountGeometry& nominal,
                   std::span<const Sighting> sightings) {
  const FullGeometry geometry(model.geometry);
  const Mat3 site_from_mount = site_from_mount_rotation(model.alignment);
  VectorXd r(2 * static_cast<Eigen::Index>(sightings.size()));
  PlatformPose warm;
  for (std::size_t k = 0; k < sightings.size(); ++k) {
    const Sighting& s = sightings[k];
    PoseSolution pose;
    if (patent_pose(nominal, geometry, s.beta_measured_rad, warm) != KinStatus::kOk ||
        pose_from_beta(geometry, s.beta_measured_rad, warm, {}, pose) != KinStatus::kOk) {
      throw std::invalid_argument(fmt::format(
          "sighting {}: the readings ({:.6f}, {:.6f}, {:.6f}) rad close no pose of the model", k,
          s.beta_measured_rad[0], s.beta_measured_rad[1], s.beta_measured_rad[2]));
    }
    const Vec3 b = site_from_mount * rf_boresight(geometry, pose.pose);
    r.segment<2>(2 * static_cast<Eigen::Index>(k)) = pointing_error_rad(s.target_site, b);
  }
  return r;
}

VectorXd delta_of(std::span<const int> indices, const VectorXd& x_scaled) {
  VectorXd delta = VectorXd::Zero(kParameterCount);
  const auto catalogue = parameters();
  for (std::size_t j = 0; j < indices.size(); ++j) {
    delta(indices[j]) = x_scaled(static_cast<Eigen::Index>(j)) * catalogue[indices[j]].scale;
  }
  return delta;
}

// Central differences in the scaled parameters: a step of 1e-3 typical sizes is far above the
// solver's 1e-10 and far below where the model bends.
MatrixXd jacobian(const PointingModel& model, const MountGeometry& nominal,
                  std::span<const Sighting> sightings, std::span<const int> indices) {
  constexpr double kStep = 1e-3;
  MatrixXd j(2 * static_cast<Eigen::Index>(sightings.size()),
             static_cast<Eigen::Index>(indices.size()));
  for (std::size_t c = 0; c < indices.size(); ++c) {
    VectorXd x = VectorXd::Zero(static_cast<Eigen::Index>(indices.size()));
    x(static_cast<Eigen::Index>(c)) = kStep;
    const VectorXd plus = residuals(moved(model, delta_of(indices, x)), nominal, sightings);
    x(static_cast<Eigen::Index>(c)) = -kStep;
    const VectorXd minus = residuals(moved(model, delta_of(indices, x)), nominal, sightings);
    j.col(static_cast<Eigen::Index>(c)) = (plus - minus) / (2.0 * kStep);
  }
  return j;
}

Identifiability analyse(const MatrixXd& j, std::span<const int> indices, double threshold) {
  const Eigen::JacobiSVD<MatrixXd> svd(j, Eigen::ComputeThinV);
  const VectorXd& sv = svd.singularValues();
  Identifiability out;
  const double largest = sv.size() > 0 && sv(0) > 0.0 ? sv(0) : 1.0;
  for (Eigen::Index k = 0; k < sv.size(); ++k) {
    const double relative = sv(k) / largest;
    out.singular_values.push_back(relative);
    if (relative >= threshold) continue;
    Combination c;
    c.singular_value = relative;
    const VectorXd v = svd.matrixV().col(k);
    for (Eigen::Index p = 0; p < v.size(); ++p) {
      if (std::abs(v(p)) >= 0.1) c.weights.emplace_back(indices[static_cast<std::size_t>(p)], v(p));
    }
    std::sort(c.weights.begin(), c.weights.end(),
              [](const auto& a, const auto& b) { return std::abs(a.second) > std::abs(b.second); });
    out.unidentified.push_back(std::move(c));
  }
  return out;
}

double rms(const VectorXd& r) {
  return r.size() == 0 ? 0.0 : std::sqrt(r.squaredNorm() / (static_cast<double>(r.size()) / 2.0));
}

// The problem as the minimiser sees it: the sightings' residuals, then, with a prior, one row per
// fitted parameter w·x (w = the sightings' σ over the prior's σ, x in typical sizes): a ridge
// that keeps what the sightings barely see near the nominal.
struct Problem {
  const PointingModel& start;
  const MountGeometry& nominal;
  std::span<const Sighting> sightings;
  std::span<const int> fitted;
  double prior_weight;
};

VectorXd stacked_residuals(const Problem& p, const VectorXd& x) {
  const VectorXd r = residuals(moved(p.start, delta_of(p.fitted, x)), p.nominal, p.sightings);
  if (p.prior_weight == 0.0) return r;
  VectorXd out(r.size() + x.size());
  out << r, p.prior_weight * x;
  return out;
}

MatrixXd stacked_jacobian(const Problem& p, const VectorXd& x) {
  const MatrixXd j =
      jacobian(moved(p.start, delta_of(p.fitted, x)), p.nominal, p.sightings, p.fitted);
  if (p.prior_weight == 0.0) return j;
  MatrixXd out(j.rows() + j.cols(), j.cols());
  out << j, p.prior_weight * MatrixXd::Identity(j.cols(), j.cols());
  return out;
}

// Levenberg–Marquardt in the SVD's basis: each combination's Gauss–Newton step damped by
// σ²/(σ² + λσ₀²), and combinations below the rank threshold left out.
struct Minimum {
  int iterations = 0;
  VectorXd residuals;  ///< stacked, at the solution
  MatrixXd jacobian;   ///< stacked, at the solution
};

Minimum minimise(const Problem& p, const FitSettings& settings, VectorXd& x) {
  VectorXd r = stacked_residuals(p, x);
  double cost = r.squaredNorm();
  double lambda = 1e-3;
  MatrixXd j = stacked_jacobian(p, x);
  int iterations = 0;
  for (; iterations < settings.max_iterations; ++iterations) {
    const Eigen::JacobiSVD<MatrixXd> svd(j, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const VectorXd& sv = svd.singularValues();
    const VectorXd projected = svd.matrixU().transpose() * r;
    bool improved = false;
    while (lambda < 1e12) {
      VectorXd coefficients = VectorXd::Zero(sv.size());
      for (Eigen::Index k = 0; k < sv.size(); ++k) {
        if (sv(k) < settings.rank_threshold * sv(0)) continue;
        coefficients(k) = -sv(k) / (sv(k) * sv(k) + lambda * sv(0) * sv(0)) * projected(k);
      }
      const VectorXd step = svd.matrixV() * coefficients;
      const VectorXd trial_x = x + step;
      const VectorXd trial_r = stacked_residuals(p, trial_x);
      if (trial_r.squaredNorm() < cost) {
        const double gain = (cost - trial_r.squaredNorm()) / std::max(cost, 1e-300);
        x = trial_x;
        r = trial_r;
        cost = r.squaredNorm();
        lambda = std::max(lambda / 10.0, 1e-12);
        // Done when the sum of squares stops falling, or the step is below a millionth of a
        // typical size (exact sightings take the sum towards zero by ever smaller shares).
        improved = gain > settings.relative_tolerance && step.lpNorm<Eigen::Infinity>() > 1e-6;
        break;
      }
      lambda *= 10.0;
    }
    if (!improved) break;
    j = stacked_jacobian(p, x);
  }
  return {iterations, std::move(r), std::move(j)};
}

void check_request(std::span<const Sighting> sightings, const FitSettings& settings) {
  if (settings.fitted.empty()) throw std::invalid_argument("no parameter to fit");
  for (int index : settings.fitted) {
    if (index < 0 || index >= kParameterCount) {
      throw std::invalid_argument(fmt::format("parameter index {} is not in the catalogue", index));
    }
  }
  if (2 * sightings.size() < settings.fitted.size() + 1) {
    throw std::invalid_argument(
        fmt::format("{} sightings give {} rows, fewer than the {} parameters "
                    "fitted and one more",
                    sightings.size(), 2 * sightings.size(), settings.fitted.size()));
  }
}

}  // namespace

std::vector<int> all_parameters() {
  std::vector<int> all(kParameterCount);
  for (int k = 0; k < kParameterCount; ++k) all[k] = k;
  return all;
}

std::vector<int> default_fitted_set() {
  std::vector<int> out;
  for (const char* name :
       {"legs[0].beta_zero_offset_rad", "legs[1].beta_zero_offset_rad",
        "legs[2].beta_zero_offset_rad", "boresight_offset_rad.x", "boresight_offset_rad.y",
        "alignment.heading_rad", "alignment.tilt_about_x_rad", "alignment.tilt_about_y_rad"}) {
    out.push_back(*parameter_index(name));
  }
  return out;
}

std::string describe(const Combination& combination) {
  std::string out;
  const auto catalogue = parameters();
  for (const auto& [index, weight] : combination.weights) {
    out += fmt::format("{}{:.2f} {}",
                       out.empty() ? (weight < 0 ? "−" : "") : (weight < 0 ? " − " : " + "),
                       std::abs(weight), catalogue[index].name);
  }
  return out;
}

Identifiability identifiability(const PointingModel& model, const MountGeometry& nominal,
                                std::span<const Sighting> sightings, std::span<const int> indices,
                                double rank_threshold) {
  return analyse(jacobian(model, nominal, sightings, indices), indices, rank_threshold);
}

FitResult fit(const PointingModel& start, const MountGeometry& nominal,
              std::span<const Sighting> sightings, const FitSettings& settings) {
  check_request(sightings, settings);
  const std::span<const int> fitted(settings.fitted);
  FitResult result;
  result.fitted = settings.fitted;
  // Refuse before fitting what the sightings cannot determine, at the start (the model is
  // near-linear over a calibration's corrections, so the answer does not depend on where).
  result.fitted_set = identifiability(start, nominal, sightings, fitted, settings.rank_threshold);
  if (mutant_active(Mutant::kFitUnidentifiedSilent)) result.fitted_set.unidentified.clear();
  if (!result.fitted_set.unidentified.empty() && !settings.identified_part_only) {
    std::string names;
    for (const Combination& c : result.fitted_set.unidentified) {
      names +=
          fmt::format("{}[{}] ({:.1e})", names.empty() ? "" : "; ", describe(c), c.singular_value);
    }
    throw std::invalid_argument("the sightings leave unidentified: " + names);
  }
  const Eigen::Index n = static_cast<Eigen::Index>(fitted.size());
  const Problem problem{start, nominal, sightings, fitted,
                        settings.prior_sigma_scales > 0.0
                            ? settings.sighting_sigma_rad / settings.prior_sigma_scales
                            : 0.0};
  VectorXd x = VectorXd::Zero(n);
  result.rms_before_rad = rms(residuals(start, nominal, sightings));
  const Minimum m = minimise(problem, settings, x);
  result.iterations = m.iterations;
  const VectorXd& stacked = m.residuals;  // the sightings' rows first
  const double cost = stacked.squaredNorm();
  const MatrixXd& j = m.jacobian;
  result.model = moved(start, delta_of(fitted, x));
  result.rms_after_rad = rms(stacked.head(2 * static_cast<Eigen::Index>(sightings.size())));
  // Standard errors: σ² (JᵀJ)⁻¹ with σ² from the residuals, back in each parameter's unit.
  const double dof = static_cast<double>(stacked.size() - n);
  const double sigma2 = dof > 0 ? cost / dof : 0.0;
  // Over the fitted combinations only: V Σ⁻² Vᵀ, the pseudo-inverse of JᵀJ.
  const Eigen::JacobiSVD<MatrixXd> svd(j, Eigen::ComputeThinV);
  MatrixXd covariance = MatrixXd::Zero(n, n);
  for (Eigen::Index k = 0; k < svd.singularValues().size(); ++k) {
    const double s_k = svd.singularValues()(k);
    if (s_k < settings.rank_threshold * svd.singularValues()(0)) continue;
    covariance += svd.matrixV().col(k) * svd.matrixV().col(k).transpose() * (sigma2 / (s_k * s_k));
  }
  const auto catalogue = parameters();
  for (Eigen::Index k = 0; k < n; ++k) {
    const double scale = catalogue[fitted[static_cast<std::size_t>(k)]].scale;
    result.values.push_back(x(k) * scale);
    result.standard_errors.push_back(std::sqrt(std::max(covariance(k, k), 0.0)) * scale);
  }
  const std::vector<int> all = all_parameters();
  result.catalogue =
      identifiability(result.model, nominal, sightings, all, settings.rank_threshold);
  return result;
}

}  // namespace zenith::ctl::calibration
