// A case's `tracking:` section: what it gives the bench, and the errors it refuses with.
#include "bench/cases/case_tracking.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "bench/cases/case_loader.hpp"
#include "bench/cases/test/case_files.hpp"

namespace zenith::bench {
namespace {

using test::load_error;
using test::test_dir;
using test::write_file;
using ::testing::HasSubstr;

constexpr const char* kHeader = R"(name: a-case
description: "A case"
duration_s: 20
start_s: 2
trajectory: {kind: hold, az_deg: 10, el_deg: 40}
)";
constexpr const char* kReceiver = "plant: {antenna: {}, beacon: {kind: geostationary}}\n";

TEST(CaseTracking, DefaultsToTheTrajectorysStartAndTheModesScanPeriod) {
  const auto dir = test_dir();
  const TestCase conical = load_case(write_file(
      dir / "conical.yaml", std::string(kHeader) + kReceiver + "tracking: {mode: conical}\n"));
  ASSERT_TRUE(conical.tracking);
  EXPECT_EQ(conical.tracking->mode, "conical");
  EXPECT_DOUBLE_EQ(conical.tracking->at_s, 2.0);
  EXPECT_DOUBLE_EQ(conical.tracking->centre_period_s, 2.0);
  const TestCase step = load_case(write_file(
      dir / "step.yaml", std::string(kHeader) + kReceiver + "tracking: {mode: step, at_s: 5}\n"));
  EXPECT_DOUBLE_EQ(step.tracking->at_s, 5.0);
  EXPECT_DOUBLE_EQ(step.tracking->centre_period_s, 0.0);
  EXPECT_DOUBLE_EQ(default_centre_period_s("cross"), 8.0);
  EXPECT_FALSE(load_case(write_file(dir / "none.yaml", std::string(kHeader))).tracking);
}

TEST(CaseTracking, RefusesBadFieldsAtTheirLine) {
  const auto dir = test_dir();
  const auto error = [&](const std::string& tail) {
    return load_error(write_file(dir / "bad.yaml", std::string(kHeader) + kReceiver + tail));
  };
  EXPECT_THAT(error("tracking: {mode: monopulse}\n"), HasSubstr(":7: tracking.mode: expected"));
  EXPECT_THAT(error("tracking: {mode: step, at_s: 20}\n"),
              HasSubstr(":7: tracking.at_s: expected a time in [0, duration_s = 20)"));
  EXPECT_THAT(error("tracking: {mode: step, centre_period_s: -1}\n"),
              HasSubstr(":7: tracking.centre_period_s"));
  EXPECT_THAT(error("tracking: {at_s: 3}\n"), HasSubstr("tracking.mode: missing required field"));
}

TEST(CaseTracking, NeedsThePlantsReceiver) {
  const auto dir = test_dir();
  EXPECT_THAT(load_error(write_file(dir / "norx.yaml",
                                    std::string(kHeader) + "tracking: {mode: conical}\n")),
              HasSubstr(":6: tracking: needs the plant's tracking receiver"));
  EXPECT_THAT(
      load_error(write_file(
          dir / "metric.yaml",
          std::string(kHeader) + "criteria:\n  - {metric: beacon_loss_p99_db, max: 0.3}\n")),
      HasSubstr(":7: criteria[0].metric: beacon_loss_p99_db needs the plant's tracking receiver"));
  EXPECT_TRUE(is_beacon_metric("acquisition_s"));
  EXPECT_FALSE(is_beacon_metric("pointing_error_rms_deg"));
}

}  // namespace
}  // namespace zenith::bench
