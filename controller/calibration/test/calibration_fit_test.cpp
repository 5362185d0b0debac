#include "controller/calibration/calibration_fit.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "controller/calibration/test/synthetic_sightings.hpp"

namespace zenith::ctl::calibration {
namespace {

constexpr MountGeometry kNominal = kDefaultMountGeometry;

std::vector<int> indices(std::initializer_list<const char*> names) {
  std::vector<int> out;
  for (const char* n : names) out.push_back(*parameter_index(n));
  return out;
}

// Every catalogue parameter off by up to twice its typical size: a mount far from nominal.
PointingModel far_off_mount(unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  Eigen::VectorXd delta(kParameterCount);
  const auto all = parameters();
  for (int k = 0; k < kParameterCount; ++k) delta(k) = u(rng) * all[k].scale;
  return moved(nominal_model(kNominal), delta);
}

// The plant's typical tolerances (plant/physics/plant_params.hpp), each error uniform within
// its tolerance: hinges 50 µm, axes 0.2 mrad, links 20 µm, encoder zeros 0.15 mrad, reflector
// 0.87 mrad, heading 0.2°, levelling 0.01°.
PointingModel typical_mount(unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd delta(kParameterCount);
  const auto all = parameters();
  for (int k = 0; k < kParameterCount; ++k) {
    const std::string& n = all[k].name;
    double tolerance = 0.0;
    if (n.find("hinge_m") != std::string::npos) tolerance = 5e-5;
    if (n.find("tilt_r") != std::string::npos || n.find("tilt_n") != std::string::npos)
      tolerance = 2e-4;
    if (n.find("link_m") != std::string::npos) tolerance = 2e-5;
    if (n.find("beta_zero") != std::string::npos) tolerance = 1.5e-4;
    if (n.find("boresight_offset") != std::string::npos) tolerance = 8.7e-4;
    if (n == "alignment.heading_rad") tolerance = deg_to_rad(0.2);
    if (n.find("alignment.tilt") != std::string::npos) tolerance = deg_to_rad(0.01);
    delta(k) = u(rng) * tolerance;
  }
  return moved(nominal_model(kNominal), delta);
}

TEST(CalibrationFit, PrintsTheCatalogueIdentifiabilityOverTheWorkspace) {
  const PointingModel truth = far_off_mount(3);
  const auto sightings = testing::workspace_sightings(truth, kNominal, 6, 12);
  std::vector<int> all(kParameterCount);
  for (int k = 0; k < kParameterCount; ++k) all[k] = k;
  const Identifiability id = identifiability(truth, kNominal, sightings, all, 1e-4);
  for (std::size_t k = 0; k < id.singular_values.size(); ++k) {
    std::printf("σ%-2zu %.3e\n", k, id.singular_values[k]);
  }
  for (const Combination& c : id.unidentified)
    std::printf("%.1e %s\n", c.singular_value, describe(c).c_str());
  EXPECT_FALSE(id.unidentified.empty());
}

// A mount off only in the default set's parameters.
PointingModel off_in_default_set(unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(kParameterCount);
  for (int k : default_fitted_set()) delta(k) = u(rng) * parameters()[k].scale;
  return moved(nominal_model(kNominal), delta);
}

double parameter_value(const PointingModel& m, int index) {
  // Each default-set parameter starts at 0 on the nominal model: its value is its change.
  const std::string& name = parameters()[index].name;
  if (name == "boresight_offset_rad.x") return m.geometry.boresight_offset_rad.x();
  if (name == "boresight_offset_rad.y") return m.geometry.boresight_offset_rad.y();
  if (name == "alignment.heading_rad") return m.alignment.heading_rad;
  if (name == "alignment.tilt_about_x_rad") return m.alignment.tilt_about_x_rad;
  if (name == "alignment.tilt_about_y_rad") return m.alignment.tilt_about_y_rad;
  return m.geometry.legs[name[5] - '0'].beta_zero_offset_rad;
}

TEST(CalibrationFit, RecoversTheDefaultSetExactlyFromExactSightings) {
  const PointingModel truth = off_in_default_set(4);
  const auto sightings = testing::workspace_sightings(truth, kNominal, 4, 8);
  FitSettings settings;
  settings.fitted = default_fitted_set();
  const FitResult r = fit(nominal_model(kNominal), kNominal, sightings, settings);
  EXPECT_GT(r.rms_before_rad, deg_to_rad(0.05));
  EXPECT_LT(r.rms_after_rad, 1e-10);
  for (std::size_t k = 0; k < r.fitted.size(); ++k) {
    EXPECT_NEAR(r.values[k], parameter_value(truth, r.fitted[k]), 1e-9)
        << parameters()[r.fitted[k]].name;
  }
  EXPECT_TRUE(r.fitted_set.unidentified.empty());
  EXPECT_LT(r.iterations, 10);
}

TEST(CalibrationFit, WithNoisySightingsTheTruthLiesWithinTheStandardErrors) {
  const PointingModel truth = off_in_default_set(5);
  const double noise_rad = deg_to_rad(0.003);
  const auto sightings = testing::workspace_sightings(truth, kNominal, 4, 8, noise_rad, 9);
  FitSettings settings;
  settings.fitted = default_fitted_set();
  const FitResult r = fit(nominal_model(kNominal), kNominal, sightings, settings);
  // Two components of noise_rad each: the residual's RMS norm is about √2 noise_rad.
  EXPECT_GT(r.rms_after_rad, 0.7 * std::sqrt(2.0) * noise_rad);
  EXPECT_LT(r.rms_after_rad, 1.2 * std::sqrt(2.0) * noise_rad);
  for (std::size_t k = 0; k < r.fitted.size(); ++k) {
    EXPECT_GT(r.standard_errors[k], 0.0);
    EXPECT_LT(std::abs(r.values[k] - parameter_value(truth, r.fitted[k])),
              4.0 * r.standard_errors[k])
        << parameters()[r.fitted[k]].name;
  }
}

TEST(CalibrationFit, RefusesWhatTheSightingsLeaveUnidentifiedNamingIt) {
  const PointingModel truth = off_in_default_set(6);
  FitSettings settings;
  settings.fitted = default_fitted_set();
  // Sightings of one direction only (a single geostationary beacon): the site's alignment and
  // the reflector's offset move that one boresight alike.
  std::vector<Sighting> one_direction(12, testing::sight(truth, kNominal, {1.0, 0.7}));
  try {
    fit(nominal_model(kNominal), kNominal, one_direction, settings);
    FAIL() << "fitted what one direction cannot separate";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("the sightings leave unidentified: "), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("alignment."), std::string::npos) << e.what();
  }
  // Moving the whole base along z moves no boresight, wherever the sightings are.
  settings.fitted =
      indices({"legs[0].lower_hinge_m.z", "legs[1].lower_hinge_m.z", "legs[2].lower_hinge_m.z",
               "legs[0].upper_hinge_m.z", "legs[1].upper_hinge_m.z", "legs[2].upper_hinge_m.z"});
  const auto grid = testing::workspace_sightings(truth, kNominal, 4, 8);
  try {
    fit(nominal_model(kNominal), kNominal, grid, settings);
    FAIL() << "fitted a shift of the base";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("legs[0].lower_hinge_m.z"), std::string::npos) << e.what();
  }
}

TEST(CalibrationFit, RefusesARequestItCannotFit) {
  const PointingModel m = nominal_model(kNominal);
  const auto grid = testing::workspace_sightings(m, kNominal, 2, 3);
  FitSettings settings;
  EXPECT_THROW(fit(m, kNominal, grid, settings), std::invalid_argument);  // nothing to fit
  settings.fitted = {kParameterCount};
  EXPECT_THROW(fit(m, kNominal, grid, settings), std::invalid_argument);  // not in the catalogue
  settings.fitted = default_fitted_set();
  const std::vector<Sighting> three(grid.begin(), grid.begin() + 3);
  try {
    fit(m, kNominal, three, settings);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "3 sightings give 6 rows, fewer than the 8 parameters fitted and one more");
  }
}

// The default set, and the whole catalogue's identified part, from the nominal model.
std::pair<FitResult, FitResult> fit_both_ways(std::span<const Sighting> sightings) {
  FitSettings settings;
  settings.fitted = default_fitted_set();
  FitResult small = fit(nominal_model(kNominal), kNominal, sightings, settings);
  settings.fitted = all_parameters();
  settings.identified_part_only = true;
  return {std::move(small), fit(nominal_model(kNominal), kNominal, sightings, settings)};
}

// What fitting leaves of typical mounts off in every parameter: the default set leaves the
// geometry's share; the catalogue's identified part, almost nothing (docs/calibration.md).
TEST(CalibrationFit, OnTypicalMountsTheIdentifiedCatalogueLeavesWhatTheDefaultSetCannot) {
  for (unsigned seed : {11u, 12u, 13u, 14u, 15u}) {
    const PointingModel truth = typical_mount(seed);
    const auto sightings = testing::workspace_sightings(truth, kNominal, 4, 8);
    const auto [small, whole] = fit_both_ways(sightings);
    std::printf(
        "mount %u: rms %.4f° before, %.4f° after the default set, %.6f° after the "
        "catalogue's %zu identified combinations\n",
        seed, rad_to_deg(small.rms_before_rad), rad_to_deg(small.rms_after_rad),
        rad_to_deg(whole.rms_after_rad),
        whole.fitted.size() - whole.fitted_set.unidentified.size());
    EXPECT_LT(small.rms_after_rad, small.rms_before_rad / 2.0);
    EXPECT_LT(whole.rms_after_rad, deg_to_rad(0.001));
    EXPECT_FALSE(whole.fitted_set.unidentified.empty());
  }
}

// The figure that matters: how well a model fitted on noisy sightings points elsewhere in the
// workspace (a second grid, between the first one's sightings), against the truth.
double validation_rms_rad(const PointingModel& fitted, const PointingModel& truth) {
  const auto check = testing::workspace_sightings(truth, kNominal, 5, 7);
  double sum2 = 0.0;
  for (const Sighting& s : check) {
    const auto b = site_boresight(fitted, kNominal, s.beta_measured_rad);
    const double e = b ? great_circle_rad(*b, s.target_site) : kPi;
    sum2 += e * e;
  }
  return std::sqrt(sum2 / static_cast<double>(check.size()));
}

TEST(CalibrationFit, FromNoisySightingsTheFittedModelPointsWellElsewhere) {
  const double noise_rad = deg_to_rad(0.003);
  for (unsigned seed : {21u, 22u, 23u}) {
    const PointingModel truth = typical_mount(seed);
    const auto sightings = testing::workspace_sightings(truth, kNominal, 6, 12, noise_rad, seed);
    const auto [small, whole] = fit_both_ways(sightings);
    const double before = validation_rms_rad(nominal_model(kNominal), truth);
    const double after_small = validation_rms_rad(small.model, truth);
    const double after_whole = validation_rms_rad(whole.model, truth);
    std::printf(
        "mount %u, %zu sightings at 0.003°: elsewhere %.4f° before, %.4f° default set, "
        "%.4f° identified catalogue\n",
        seed, sightings.size(), rad_to_deg(before), rad_to_deg(after_small),
        rad_to_deg(after_whole));
    EXPECT_LT(after_whole, after_small);
    EXPECT_LT(after_whole, 2.0 * noise_rad);  // 73 sightings average the noise down
  }
}

// Sightings as noisy as the scan's (0.03°): without a prior the fit spends the noise on what
// the sightings barely see, and the mount's hinges wander by millimetres; with one they stay
// near the nominal and the model points better elsewhere.
TEST(CalibrationFit, APriorKeepsWhatTheSightingsBarelySeeNearTheNominal) {
  const double noise_rad = deg_to_rad(0.03);
  const PointingModel truth = typical_mount(31);
  const auto sightings = testing::workspace_sightings(truth, kNominal, 6, 12, noise_rad, 31);
  FitSettings settings;
  settings.fitted = all_parameters();
  settings.identified_part_only = true;
  const FitResult free_fit = fit(nominal_model(kNominal), kNominal, sightings, settings);
  settings.prior_sigma_scales = 1.0;
  settings.sighting_sigma_rad = noise_rad;
  const FitResult ridge = fit(nominal_model(kNominal), kNominal, sightings, settings);
  const auto largest_hinge_m = [](const FitResult& r) {
    double out = 0.0;
    for (std::size_t k = 0; k < r.fitted.size(); ++k) {
      if (parameters()[r.fitted[k]].name.find("hinge_m") != std::string::npos) {
        out = std::max(out, std::abs(r.values[k]));
      }
    }
    return out;
  };
  const double free_elsewhere = validation_rms_rad(free_fit.model, truth);
  const double ridge_elsewhere = validation_rms_rad(ridge.model, truth);
  std::printf(
      "0.03° sightings: hinges up to %.3f mm without a prior, %.3f mm with; elsewhere "
      "%.4f° and %.4f°\n",
      largest_hinge_m(free_fit) * 1e3, largest_hinge_m(ridge) * 1e3, rad_to_deg(free_elsewhere),
      rad_to_deg(ridge_elsewhere));
  EXPECT_LT(largest_hinge_m(ridge), largest_hinge_m(free_fit) / 3.0);
  EXPECT_LT(ridge_elsewhere, free_elsewhere);
}

}  // namespace
}  // namespace zenith::ctl::calibration
