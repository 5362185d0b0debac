// Calibration-side mutants (controller/calibration, controller/config): the calibration applied
// with a sign flipped, and the fit that does not say what its sightings leave unidentified. The
// second is the fit tool's (zenith-calibrate), which the bench's cases never run as a mutant:
// the check that catches it is the fit's refusal, run here with the mutant off and on.
#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>
#include <vector>

#include "controller/calibration/calibration_file.hpp"
#include "controller/calibration/calibration_fit.hpp"
#include "controller/calibration/test/synthetic_sightings.hpp"
#include "controller/config/acu_config.hpp"
#include "controller/mutation/mutant.hpp"
#include "tools/testing/test_dir.hpp"

namespace zenith::ctl {
namespace {

constexpr MountGeometry kNominal = kDefaultMountGeometry;

TEST(CalibrationMutants, CalibrationSignNegatesTheReflectorOffset) {
  calibration::PointingModel model = calibration::nominal_model(kNominal);
  model.geometry.boresight_offset_rad = Vec2(deg_to_rad(0.03), deg_to_rad(-0.02));
  const auto dir = zenith::testing::fresh_test_dir("calibration_sign_mutant");
  const auto file = dir / "calibration.yaml";
  std::ofstream(file) << calibration::format_calibration({kNominal, model, {}});
  AcuConfig right = default_acu_config();
  apply_calibration(right, file);
  ASSERT_TRUE(right.control.calibrated_geometry);
  EXPECT_NEAR(right.control.calibrated_geometry->boresight_offset_rad.x(), deg_to_rad(0.03), 1e-12);

  ScopedMutant mutant(Mutant::kCalibrationSign);
  AcuConfig wrong = default_acu_config();
  apply_calibration(wrong, file);
  EXPECT_NEAR(wrong.control.calibrated_geometry->boresight_offset_rad.x(), deg_to_rad(-0.03),
              1e-12);
  EXPECT_NEAR(wrong.control.calibrated_geometry->boresight_offset_rad.y(), deg_to_rad(0.02), 1e-12);
}

// The fit's refusal (calibration_fit_test's RefusesWhatTheSightingsLeaveUnidentifiedNamingIt):
// true when a named set that one direction cannot separate is refused, naming it.
bool refuses_one_direction() {
  const calibration::PointingModel nominal = calibration::nominal_model(kNominal);
  calibration::PointingModel truth = nominal;
  truth.geometry.boresight_offset_rad = Vec2(deg_to_rad(0.02), 0.0);
  truth.alignment.heading_rad = deg_to_rad(0.05);
  calibration::FitSettings settings;
  settings.fitted = calibration::default_fitted_set();
  const std::vector<calibration::Sighting> one_direction(
      12, calibration::testing::sight(truth, kNominal, {1.0, 0.7}));
  try {
    calibration::fit(nominal, kNominal, one_direction, settings);
    return false;
  } catch (const std::invalid_argument& e) {
    return std::string(e.what()).find("the sightings leave unidentified: ") != std::string::npos;
  }
}

TEST(CalibrationMutants, FitUnidentifiedSilentIsCaughtByTheRefusal) {
  EXPECT_TRUE(refuses_one_direction());
  ScopedMutant mutant(Mutant::kFitUnidentifiedSilent);
  EXPECT_FALSE(refuses_one_direction()) << "the mutant is not reached";
}

}  // namespace
}  // namespace zenith::ctl
