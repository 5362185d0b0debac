// `calibration: run` without running it: the passes' case files, the cache key and folder, and the
// case as it runs afterwards. The procedure itself runs end to end in the catalogue's
// calibrated cases (case.calibrated-pass).
#include "bench/run/plant_calibration.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>
#include <yaml-cpp/yaml.h>

#include <fstream>

#include "bench/cases/case_loader.hpp"
#include "tools/testing/test_dir.hpp"

namespace zenith::bench {
namespace {

namespace fs = std::filesystem;

struct Fixture {
  fs::path dir = zenith::testing::fresh_test_dir("zenith_bench_plant_calibration");
  RunOptions options;
  Fixture() {
    options.controller_path = write("controller", "controller bytes");
    options.calibrate_path = write("calibrate", "fit tool bytes");
  }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
};

TestCase calibrated_case(std::int64_t seed) {
  TestCase c;
  c.name = "some-case";
  c.plant.node =
      YAML::Load("{profile: typical, beacon: {kind: geo}, loads: {wind: {mean_speed: 3}}}");
  c.plant.node["seed"] = seed;
  c.plant_seed = seed;
  c.controller_config.node = YAML::Load("{control: {alignment: {heading_deg: 12}}}");
  c.calibration_run_line = 4;
  return c;
}

TEST(PlantCalibration, EachPassIsACaseOnThePlantDrawWithTheTrackedBeacon) {
  const Fixture f;
  const TestCase c = calibrated_case(1007);
  ASSERT_EQ(calibration_passes().size(), 10u);
  for (std::size_t k = 0; k < calibration_passes().size(); ++k) {
    const fs::path file = f.dir / ("pass-" + std::to_string(k) + ".yaml");
    std::ofstream(file) << calibration_pass_yaml(c, k);
    const TestCase pass = load_case(file);  // valid as a case
    EXPECT_EQ(pass.name, "calibration-pass-" + std::to_string(k));
    EXPECT_EQ(pass.plant_seed, 1007);
    EXPECT_EQ(pass.plant_profile, "typical");
    EXPECT_TRUE(pass.beacon_from_trajectory);  // the case's geo beacon replaced
    EXPECT_EQ(pass.plant.node["loads"]["wind"]["mean_speed"].as<double>(), 3.0);
    ASSERT_TRUE(pass.tracking);
    EXPECT_EQ(pass.tracking->mode, "conical");
    EXPECT_EQ(pass.controller_mode, ControllerMode::kWorkspace);
    EXPECT_EQ(pass.controller_config.node["control"]["alignment"]["heading_deg"].as<double>(),
              12.0);
    EXPECT_TRUE(pass.controller_config.node["tracking"]["beamwidth_deg"]);
    EXPECT_EQ(pass.controller_config.node["supervision"]["beta_alpha_threshold_deg"].as<double>(),
              2.0);
    EXPECT_FALSE(pass.record.bus_log);
    EXPECT_FALSE(pass.calibration_run());
    const auto& trajectory = std::get<PassTrajectory>(pass.trajectory);
    EXPECT_EQ(trajectory.max_elevation_deg, calibration_passes()[k].max_elevation_deg);
  }
  // The case's own plant section is not changed by the passes'.
  EXPECT_EQ(c.plant.node["beacon"]["kind"].as<std::string>(), "geo");
}

TEST(PlantCalibration, TheKeyIsWhatMadeTheCalibration) {
  Fixture f;
  const std::string key = calibration_key(calibrated_case(1000), f.options);
  EXPECT_EQ(key.size(), 16u);
  TestCase renamed = calibrated_case(1000);
  renamed.name = "another-case";  // the same mount: the same calibration
  EXPECT_EQ(calibration_key(renamed, f.options), key);
  EXPECT_NE(calibration_key(calibrated_case(1001), f.options), key);
  TestCase configured = calibrated_case(1000);
  configured.controller_config.node["control"]["alignment"]["heading_deg"] = 13;
  EXPECT_NE(calibration_key(configured, f.options), key);
  RunOptions rebuilt = f.options;
  rebuilt.controller_path = f.write("controller-2", "other controller bytes");
  EXPECT_NE(calibration_key(calibrated_case(1000), rebuilt), key);
  RunOptions other_fit = f.options;
  other_fit.calibrate_path = f.write("calibrate-2", "other fit tool bytes");
  EXPECT_NE(calibration_key(calibrated_case(1000), other_fit), key);
  RunOptions missing = f.options;
  missing.controller_path = (f.dir / "nowhere").string();
  EXPECT_THROW(calibration_key(calibrated_case(1000), missing), std::runtime_error);
}

TEST(PlantCalibration, TheCacheComesFromTheEnvironment) {
  const char* xdg = getenv("XDG_CACHE_HOME");
  const std::string saved = xdg != nullptr ? xdg : "";
  setenv("XDG_CACHE_HOME", "/var/cache/someone", 1);
  EXPECT_EQ(default_calibration_cache(), fs::path("/var/cache/someone/zenith/calibrations"));
  unsetenv("XDG_CACHE_HOME");
  const char* home = getenv("HOME");
  if (home != nullptr && *home != '\0') {
    EXPECT_EQ(default_calibration_cache(), fs::path(home) / ".cache/zenith/calibrations");
  }
  if (xdg != nullptr) setenv("XDG_CACHE_HOME", saved.c_str(), 1);
}

TEST(PlantCalibration, AMadeCalibrationIsTakenFromTheCache) {
  Fixture f;
  f.options.calibration_cache = f.dir / "cache";
  const TestCase c = calibrated_case(1000);
  const fs::path made = f.options.calibration_cache / calibration_key(c, f.options);
  fs::create_directories(made);
  std::ofstream(made / "calibration.yaml") << "version: 1\n";
  std::ofstream(made / "fit.txt") << "report\n";
  // No pass runs (there is no controller to run): the folder is the answer.
  const PlantCalibration cal = calibrate_plant(c, f.options);
  EXPECT_TRUE(cal.from_cache);
  EXPECT_EQ(cal.file, made / "calibration.yaml");
  EXPECT_EQ(cal.fit_report, made / "fit.txt");
}

TEST(PlantCalibration, TheCaseRunsWithTheFileAndKeepsItsOwnConfig) {
  const TestCase c = calibrated_case(1000);
  const TestCase run = with_calibration(c, "/cache/k/calibration.yaml");
  EXPECT_EQ(run.controller_config.node["calibration"].as<std::string>(),
            "/cache/k/calibration.yaml");
  EXPECT_EQ(run.controller_config.node["control"]["alignment"]["heading_deg"].as<double>(), 12.0);
  EXPECT_FALSE(c.controller_config.node["calibration"]);
  TestCase bare = c;
  bare.controller_config.node.reset();
  EXPECT_EQ(
      with_calibration(bare, "/c.yaml").controller_config.node["calibration"].as<std::string>(),
      "/c.yaml");
}

}  // namespace
}  // namespace zenith::bench
