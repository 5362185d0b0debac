#include "controller/calibration/calibration_file.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <string>

#include <unistd.h>

#include "tools/config/yaml_reader.hpp"

namespace zenith::ctl::calibration {
namespace {

constexpr MountGeometry kNominal = kDefaultMountGeometry;

Calibration example() {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd delta(kParameterCount);
  for (int k = 0; k < kParameterCount; ++k) delta(k) = u(rng) * parameters()[k].scale;
  Calibration c;
  c.mount = kNominal;
  c.model = moved(nominal_model(kNominal, {deg_to_rad(30.0), 0.0, 0.0}), delta);
  c.fit = {73, 0.1081, 0.0031, 28, {"0.58 legs[0].lower_hinge_m.z + 0.58 legs[1].lower_hinge_m.z"}};
  return c;
}

// The message a text gives, or "" when it reads.
std::string error_of(const std::string& text, const MountGeometry& mount = kNominal) {
  try {
    parse_calibration(text, "calibration.yaml", mount);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST(CalibrationFile, WhatIsWrittenReadsBackToTheSameModel) {
  const Calibration c = example();
  const Calibration back = parse_calibration(format_calibration(c), "calibration.yaml", kNominal);
  for (int i = 0; i < 3; ++i) {
    const FullLeg& a = c.model.geometry.legs[i];
    const FullLeg& b = back.model.geometry.legs[i];
    EXPECT_LT((a.lower_hinge_m - b.lower_hinge_m).norm(), 1e-12);
    EXPECT_LT((a.upper_hinge_m - b.upper_hinge_m).norm(), 1e-12);
    EXPECT_LT((a.lower_axis - b.lower_axis).norm(), 1e-11);
    EXPECT_LT((a.upper_axis - b.upper_axis).norm(), 1e-11);
    EXPECT_NEAR(a.lower_link_m, b.lower_link_m, 1e-12);
    EXPECT_NEAR(a.upper_link_m, b.upper_link_m, 1e-12);
    EXPECT_NEAR(a.beta_zero_offset_rad, b.beta_zero_offset_rad, 1e-14);
  }
  EXPECT_LT(
      (c.model.geometry.boresight_offset_rad - back.model.geometry.boresight_offset_rad).norm(),
      1e-14);
  EXPECT_NEAR(back.model.alignment.heading_rad, c.model.alignment.heading_rad, 1e-12);
  EXPECT_NEAR(back.model.alignment.tilt_about_y_rad, c.model.alignment.tilt_about_y_rad, 1e-14);
  EXPECT_EQ(back.fit.sightings, 73);
  EXPECT_EQ(back.fit.identified, 28);
  EXPECT_EQ(back.fit.unidentified, c.fit.unidentified);
  // The log line names what is used.
  EXPECT_NE(describe(back).find("heading 29.9728°"), std::string::npos) << describe(back);
}

TEST(CalibrationFile, AnotherVersionIsRefused) {
  const std::string text = replaced(format_calibration(example()), "version: 1", "version: 2");
  EXPECT_EQ(error_of(text),
            "calibration.yaml:2: version: this controller reads calibration "
            "version 1, the file is version 2");
  EXPECT_EQ(
      error_of(replaced(format_calibration(example()), "version: 1\n", "")),
      "calibration.yaml:1: <root>: expected a `version: 1` line: is this a calibration file?");
}

TEST(CalibrationFile, AnotherMountsFileIsRefused) {
  const std::string text = format_calibration(example());
  MountGeometry other = kNominal;
  other.link_length_m = 0.35;
  EXPECT_EQ(error_of(text, other),
            "calibration.yaml:3: mount.link_length_m: this calibration is "
            "of a mount with 0.3 m, the controller's control.geometry has "
            "0.35 m");
  // Right dimensions, but a hinge 8 mm away from where this mount has it.
  const Calibration c = example();
  Calibration far = c;
  far.model.geometry.legs[1].upper_hinge_m.x() += 8e-3;
  const std::string message = error_of(format_calibration(far));
  std::printf("%s\n", message.c_str());  // the example of docs/calibration.md
  EXPECT_NE(message.find("legs[1].upper_hinge_m: its distance (m) from the nominal mount is"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("a calibration of another mount?"), std::string::npos);
}

TEST(CalibrationFile, BadFieldsAreNamedWithTheirLine) {
  const std::string text = format_calibration(example());
  EXPECT_NE(error_of(replaced(text, "legs:", "legz:")).find("calibration.yaml:6: legz"),
            std::string::npos)
      << error_of(replaced(text, "legs:", "legz:"));
  const std::string two_legs = text.substr(0, text.rfind("  - {")) + "fit: {sightings: 3}\n";
  EXPECT_NE(error_of(two_legs).find("legs: expected a list of exactly 3 legs"), std::string::npos)
      << error_of(two_legs);
  EXPECT_NE(error_of(replaced(text, "boresight_offset_rad: [", "boresight_offset_rad: [0.5, "))
                .find("boresight_offset_rad"),
            std::string::npos);
}

TEST(CalibrationFile, AMissingFileSaysSo) {
  try {
    read_calibration("/nonexistent/calibration.yaml", kNominal);
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/calibration.yaml: cannot open the file");
  }
  const std::string path =
      ::testing::TempDir() + "/calibration_file_test-" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(path) << format_calibration(example());
  const int sightings = read_calibration(path, kNominal).fit.sightings;
  std::remove(path.c_str());
  EXPECT_EQ(sightings, 73);
}

}  // namespace
}  // namespace zenith::ctl::calibration
