// The case's plant and controller sections go to the processes' own parsers before a run, and
// their errors come back naming the case file, the section's line and the field.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <utility>

#include "bench/app/process_configs.hpp"
#include "bench/cases/case_loader.hpp"
#include "bench/oracle/site_direction.hpp"
#include "bench/oracle/target_oracle.hpp"
#include "tools/config/yaml_reader.hpp"

using namespace zenith;

namespace {

// A case file in the test's temporary folder, removed when the object goes.
struct CaseFile {
  std::filesystem::path path;
  CaseFile(const std::string& name, const std::string& text)
      : path(std::filesystem::path(::testing::TempDir()) /
             (name + "_" + std::to_string(getpid()) + ".yaml")) {
    std::ofstream(path) << text;
  }
  ~CaseFile() {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
  CaseFile(const CaseFile&) = delete;
  CaseFile& operator=(const CaseFile&) = delete;
};

const char* kHead =
    "name: x\n"
    "description: \"d\"\n"
    "duration_s: 5\n"
    "trajectory: {kind: hold}\n";

std::string error_of(const std::string& name, const std::string& text) {
  const CaseFile file(name, kHead + text);
  try {
    bench::check_process_configs(bench::load_case(file.path), ZENITH_ACU_PATH);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ProcessConfigs, PlantSectionWithFaultsAndSeedBecomesThePlantsFile) {
  const CaseFile file("good", std::string(kHead) +
                                  "plant: {profile: worn, seed: 7}\n"
                                  "faults:\n"
                                  "  - {at_s: 2, target: encoder_1, kind: dropout}\n");
  const bench::TestCase c = bench::load_case(file.path);
  EXPECT_NO_THROW(bench::check_process_configs(c, ZENITH_ACU_PATH));
  const YAML::Node plant = YAML::Load(bench::plant_config_yaml(c));
  EXPECT_EQ(plant["profile"].as<std::string>(), "worn");
  EXPECT_FALSE(plant["seed"]);
  EXPECT_EQ(plant["physics"]["seed"].as<int>(), 7);
  ASSERT_EQ(plant["faults"].size(), 1u);
  EXPECT_EQ(plant["faults"][0]["target"].as<std::string>(), "encoder_1");
  EXPECT_TRUE(bench::controller_config_yaml(c).empty());
}

TEST(ProcessConfigs, PlantErrorsNameTheCaseLineAndField) {
  const std::string e = error_of("bad_plant", "plant:\n  loads: {wind: {mean_speed: 3}}\n");
  EXPECT_NE(e.find("bad_plant"), std::string::npos) << e;
  EXPECT_NE(e.find(".yaml:6: plant.loads.wind.mean_speed: unknown key"), std::string::npos) << e;
}

TEST(ProcessConfigs, FaultErrorsComeFromThePlantsOwnTable) {
  const std::string e =
      error_of("bad_fault", "faults:\n  - {at_s: 1, target: drive_1, kind: dropout}\n");
  EXPECT_NE(e.find("plant.faults[0]"), std::string::npos) << e;
  EXPECT_NE(e.find("dropout"), std::string::npos) << e;
}

TEST(ProcessConfigs, ControllerErrorsNameTheCaseLineAndField) {
  const std::string e =
      error_of("bad_acu", "controller:\n  config:\n    loop: {input_window_ms: 20}\n");
  EXPECT_NE(e.find(".yaml:7: controller.config.loop.input_window_ms"), std::string::npos) << e;
}

TEST(ProcessConfigs, ControllerSyntaxErrorsNameTheCaseLine) {
  const std::string e = error_of(
      "bad_acu_value", "controller:\n  config:\n    control: {alignment: {heading_deg: 500}}\n");
  EXPECT_NE(e.find(".yaml:7: controller.config.control.alignment.heading_deg: expected a number"),
            std::string::npos)
      << e;
}

// The controller under test checks its own section: a binary that cannot run says so.
TEST(ProcessConfigs, AControllerThatCannotRunIsNamed) {
  const CaseFile file("no_acu", std::string(kHead) + "controller:\n  config:\n    loop: {}\n");
  try {
    bench::check_process_configs(bench::load_case(file.path), "/nonexistent/zenith-acu");
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot run /nonexistent/zenith-acu"), std::string::npos)
        << e.what();
  }
}

namespace {

const char* kPassHead =
    "name: x\n"
    "description: \"d\"\n"
    "duration_s: 20\n"
    "trajectory: {kind: pass, max_elevation_deg: 60, heading_deg: 30, culmination_s: 10}\n";

}  // namespace

TEST(ProcessConfigs, TheRfSectionsOfTheCasesPlantGoToThePlantsFile) {
  const CaseFile file("rf", std::string(kHead) +
                                "plant:\n"
                                "  antenna: {diameter_m: 2.4}\n"
                                "  beacon: {kind: geostationary}\n"
                                "  receiver: {scintillation_sigma_db: 0}\n");
  const bench::TestCase c = bench::load_case(file.path);
  EXPECT_FALSE(c.beacon_from_trajectory);
  EXPECT_NO_THROW(bench::check_process_configs(c, ZENITH_ACU_PATH));
  const YAML::Node plant = YAML::Load(bench::plant_config_yaml(c));
  EXPECT_EQ(plant["antenna"]["diameter_m"].as<double>(), 2.4);
  EXPECT_EQ(plant["beacon"]["kind"].as<std::string>(), "geostationary");
  EXPECT_EQ(plant["receiver"]["scintillation_sigma_db"].as<double>(), 0.0);
}

TEST(ProcessConfigs, ABeaconFromTheTrajectoryFliesTheOraclesTarget) {
  const CaseFile file(
      "rf_track", std::string(kPassHead) + "plant:\n  beacon: {kind: track, from: trajectory}\n");
  const bench::TestCase c = bench::load_case(file.path);
  ASSERT_TRUE(c.beacon_from_trajectory);
  EXPECT_NO_THROW(bench::check_process_configs(c, ZENITH_ACU_PATH));
  const YAML::Node beacon = YAML::Load(bench::plant_config_yaml(c))["beacon"];
  EXPECT_FALSE(beacon["from"]);
  EXPECT_EQ(beacon["kind"].as<std::string>(), "track");
  const YAML::Node track = beacon["track"];
  // From start_s (1 s) to the end of the case (20 s), a row a second.
  ASSERT_EQ(track.size(), 20u);
  const bench::TargetOracle oracle(c);
  for (std::size_t i = 0; i < track.size(); ++i) {
    const double t_s = track[i][0].as<double>();
    EXPECT_DOUBLE_EQ(t_s, 1.0 + static_cast<double>(i));
    const auto want = oracle.target_at(std::llround(t_s * 1e9));
    ASSERT_TRUE(want.has_value());
    const Eigen::Vector3d row =
        bench::site_unit(track[i][1].as<double>(), track[i][2].as<double>());
    EXPECT_LT(bench::angle_between_deg(row, *want), 1e-9) << "row " << i;
  }
}

TEST(ProcessConfigs, ABeaconFromTheTrajectoryIsCheckedWithLineAndField) {
  const std::pair<const char*, const char*> cases[] = {
      {"plant:\n  beacon: {kind: track, from: orbit}\n",
       ".yaml:6: plant.beacon.from: expected one of trajectory, got \"orbit\""},
      {"plant:\n  beacon: {kind: geostationary, from: trajectory}\n",
       ".yaml:6: plant.beacon.from: needs kind: track"},
      {"plant:\n  beacon:\n    kind: track\n    from: trajectory\n    track: []\n",
       ".yaml:9: plant.beacon.track: give the track or from: trajectory, not both"},
      // kHead's trajectory holds where the antenna is: no direction to fly.
      {"plant:\n  beacon: {kind: track, from: trajectory}\n",
       ".yaml:6: plant.beacon.from: the trajectory holds where the antenna is"},
  };
  for (const auto& [text, want] : cases) {
    const std::string e = error_of("rf_from", text);
    EXPECT_NE(e.find(want), std::string::npos) << e;
  }
}
