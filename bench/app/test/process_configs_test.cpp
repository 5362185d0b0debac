// The case's plant and controller sections go to the processes' own parsers before a run, and
// their errors come back naming the case file, the section's line and the field.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "bench/app/process_configs.hpp"
#include "bench/cases/case_loader.hpp"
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
