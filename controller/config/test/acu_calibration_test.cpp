// acu.yaml's `calibration:` key and apply_calibration: the calibrated geometry and its site
// alignment reach the control config; a file that does not fit is refused naming it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "controller/calibration/calibration_file.hpp"
#include "controller/config/acu_config.hpp"
#include "tools/config/yaml_reader.hpp"
#include "tools/testing/test_dir.hpp"

namespace zenith::ctl {
namespace {

namespace fs = std::filesystem;

calibration::Calibration example() {
  calibration::Calibration c;
  c.mount = kDefaultMountGeometry;
  c.model = calibration::nominal_model(kDefaultMountGeometry, {deg_to_rad(12.5), 0.0, 0.0});
  c.model.geometry.boresight_offset_rad = Vec2(8e-4, -3e-4);
  c.model.geometry.legs[1].beta_zero_offset_rad = 1e-4;
  c.fit.sightings = 40;
  return c;
}

void write(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

TEST(AcuCalibration, TheFileBesideTheConfigurationGivesTheGeometryAndTheAlignment) {
  const fs::path dir = zenith::testing::fresh_test_dir("acu_calibration");  // one per test
  write(dir / "cal.yaml", calibration::format_calibration(example()));
  write(dir / "acu.yaml", "control:\n  alignment: {heading_deg: 10}\ncalibration: cal.yaml\n");
  const AcuConfig c = load_acu_config(dir / "acu.yaml");
  ASSERT_TRUE(c.control.calibrated_geometry);
  EXPECT_NEAR(c.control.calibrated_geometry->boresight_offset_rad.x(), 8e-4, 1e-15);
  EXPECT_NEAR(c.control.calibrated_geometry->legs[1].beta_zero_offset_rad, 1e-4, 1e-15);
  EXPECT_NEAR(c.control.alignment.heading_rad, deg_to_rad(12.5), 1e-12);  // the calibration's
  EXPECT_EQ(c.calibration_path, dir / "cal.yaml");
  EXPECT_NE(c.calibration_summary.find("heading 12.5000°"), std::string::npos)
      << c.calibration_summary;
  // Without the key: the patent's estimator, the configured alignment.
  const AcuConfig plain =
      parse_acu_config_string("control:\n  alignment: {heading_deg: 10}\n", "a.yaml");
  EXPECT_FALSE(plain.control.calibrated_geometry);
  EXPECT_NEAR(plain.control.alignment.heading_rad, deg_to_rad(10.0), 1e-12);
}

TEST(AcuCalibration, AFileThatDoesNotFitIsRefusedNamingIt) {
  const fs::path dir = zenith::testing::fresh_test_dir("acu_calibration");  // one per test
  write(dir / "cal.yaml", calibration::format_calibration(example()));
  // The controller's mount is another one: the calibration's own line says so.
  write(dir / "other.yaml", "control:\n  geometry: {link_length_m: 0.32}\ncalibration: cal.yaml\n");
  try {
    load_acu_config(dir / "other.yaml");
    FAIL();
  } catch (const config::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find((dir / "cal.yaml").string() + ":3: mount.link_length_m: this calibration "
                                                   "is of a mount with 0.3 m"),
              std::string::npos)
        << m;
  }
  write(dir / "missing.yaml", "calibration: nowhere.yaml\n");
  try {
    load_acu_config(dir / "missing.yaml");
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "nowhere.yaml").string() + ": cannot open the file");
  }
}

}  // namespace
}  // namespace zenith::ctl
