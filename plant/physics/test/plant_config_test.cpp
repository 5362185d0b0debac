// The plant-model YAML: profile + overrides (whole sections and per leg), embedding in a larger
// config, files with a geometry section, and errors that name file, line and field.
#include "plant/physics/plant_config.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace zenith::plant {
namespace {

PlantParams parse(const std::string& text) {
  return parse_plant_model_string(text, "plant.yaml").params;
}

TEST(PlantConfig, EmptyMeansTheTypicalProfile) {
  const PlantParams p = parse("");
  const PlantParams typical = profile("typical");
  EXPECT_EQ(p.profile, "typical");
  EXPECT_EQ(p.drives[2].backlash_arcmin, typical.drives[2].backlash_arcmin);
  EXPECT_EQ(p.sensors.upper[1].clock_drift_ppm, typical.sensors.upper[1].clock_drift_ppm);
}

TEST(PlantConfig, ProfileThenOverridesOfAnyField) {
  const PlantParams p = parse(R"(
drives:
  backlash_arcmin: 5
  transmission_error_arcsec: [30, 12]
  legs:
    - {}
    - {backlash_arcmin: 7.5, max_motor_torque_Nm: 2}
    -
physics:
  seed: 18446744073709551615
  step_ns: 500000
  substeps: 2
  geometry_tolerance: {link_length_m: 1e-5}
  geometry_draw: {min_fraction: 0.5, max_fraction: 0.75}
sensors:
  upper_encoder:
    resolution_bits: 17
    legs: [{zero_offset_rad: 0.001}, {}, {latency_ns: 750000}]
  motor_encoder: {counts_per_rev: 131072}
  zero_offset_draw: {max_fraction: 2}
loads:
  payload: {mass_kg: 8.5, com_upper_m: [0, 0.01, 0.2]}
  wind: {mean_speed_m_s: 9, direction_rad: 1.2}
profile: worn   # applied first, wherever it is written
)");
  EXPECT_EQ(p.profile, "worn");
  EXPECT_EQ(p.drives[0].backlash_arcmin, 5.0);
  EXPECT_EQ(p.drives[1].backlash_arcmin, 7.5);
  EXPECT_EQ(p.drives[2].backlash_arcmin, 5.0);
  EXPECT_EQ(p.drives[1].max_motor_torque_Nm, 2.0);
  EXPECT_EQ(p.drives[0].max_motor_torque_Nm, DriveParams{}.max_motor_torque_Nm);
  EXPECT_EQ(p.drives[2].transmission_error_arcsec[1], 12.0);
  EXPECT_EQ(p.drives[0].motor_coulomb_Nm, profile("worn").drives[0].motor_coulomb_Nm);  // kept
  EXPECT_EQ(p.physics.seed, 18446744073709551615ULL);
  EXPECT_EQ(p.physics.step_ns, 500000);
  EXPECT_EQ(p.physics.substeps, 2);
  EXPECT_EQ(p.physics.geometry_tolerance.link_length_m, 1e-5);
  EXPECT_EQ(p.physics.geometry_draw.min_fraction, 0.5);
  EXPECT_EQ(p.sensors.upper[0].resolution_bits, 17);
  EXPECT_EQ(p.sensors.upper[0].zero_offset_rad, 0.001);
  EXPECT_EQ(p.sensors.upper[2].latency_ns, 750000);
  EXPECT_EQ(p.sensors.upper[1].latency_ns, UpperEncoderParams{}.latency_ns);
  EXPECT_EQ(p.sensors.motor[1].counts_per_rev, 131072u);
  EXPECT_EQ(p.sensors.zero_offset_draw.max_fraction, 2.0);
  EXPECT_EQ(p.loads.payload.mass_kg, 8.5);
  EXPECT_EQ(p.loads.payload.com_upper_m.z(), 0.2);
  EXPECT_EQ(p.loads.wind.mean_speed_m_s, 9.0);
}

TEST(PlantConfig, ReadsTheMountErrorModel) {
  const PlantParams p = parse(R"(
physics:
  joint_clearance:
    radial_m: [1e-5, 0, 2e-5]
    tolerance_m: 2e-5
    draw: {min_fraction: 0.5, max_fraction: 1}
    contact_force_N: 2
  compliance: {link_bending_m_per_N: 1e-6, link_axial_m_per_N: 1e-8, reflector_rad_per_Nm: 1e-5}
sensors:
  upper_encoder:
    second_harmonic_rad: 1e-4
    legs:
      - {second_harmonic_phase_rad: 0.5, mounting_offset_m: 5e-6, mounting_offset_phase_rad: 1}
      - {mounting_tilt_rad: 0.01, mounting_tilt_phase_rad: -1, coupling_radius_m: 0.02}
      - {}
  draw_encoder_phases: false
  mounting_offset_tolerance_m: 2e-5
  mounting_tilt_tolerance_rad: 0.01
  mounting_draw: {max_fraction: 0.5}
loads:
  thermal:
    reference_c: 22
    link_expansion_per_k: 12e-6
    platform_expansion_per_k: 23e-6
    update_period_ns: 500000000
    timeline:
      - {at_s: 0, uniform_c: 25}
      - {at_s: 600, uniform_c: 35, gradient_c: 6, gradient_azimuth_deg: 40}
)");
  const JointClearanceParams& c = p.physics.joint_clearance;
  EXPECT_EQ(c.radial_m, (std::array<double, 3>{1e-5, 0.0, 2e-5}));
  EXPECT_EQ(c.tolerance_m, 2e-5);
  EXPECT_EQ(c.draw.min_fraction, 0.5);
  EXPECT_EQ(c.contact_force_N, 2.0);
  EXPECT_EQ(p.physics.compliance.link_bending_m_per_N, 1e-6);
  EXPECT_EQ(p.physics.compliance.link_axial_m_per_N, 1e-8);
  EXPECT_EQ(p.physics.compliance.reflector_rad_per_Nm, 1e-5);
  EXPECT_EQ(p.sensors.upper[2].second_harmonic_rad, 1e-4);
  EXPECT_EQ(p.sensors.upper[0].second_harmonic_phase_rad, 0.5);
  EXPECT_EQ(p.sensors.upper[0].mounting_offset_m, 5e-6);
  EXPECT_EQ(p.sensors.upper[0].mounting_offset_phase_rad, 1.0);
  EXPECT_EQ(p.sensors.upper[1].mounting_tilt_rad, 0.01);
  EXPECT_EQ(p.sensors.upper[1].mounting_tilt_phase_rad, -1.0);
  EXPECT_EQ(p.sensors.upper[1].coupling_radius_m, 0.02);
  EXPECT_EQ(p.sensors.upper[2].coupling_radius_m, UpperEncoderParams{}.coupling_radius_m);
  EXPECT_FALSE(p.sensors.draw_encoder_phases);
  EXPECT_EQ(p.sensors.mounting_offset_tolerance_m, 2e-5);
  EXPECT_EQ(p.sensors.mounting_tilt_tolerance_rad, 0.01);
  EXPECT_EQ(p.sensors.mounting_draw.max_fraction, 0.5);
  const ThermalParams& t = p.loads.thermal;
  EXPECT_EQ(t.reference_c, 22.0);
  EXPECT_EQ(t.link_expansion_per_k, 12e-6);
  EXPECT_EQ(t.update_period_ns, 500'000'000);
  ASSERT_EQ(t.timeline.size(), 2u);  // replaces the profile's
  EXPECT_EQ(t.timeline[0].uniform_c, 25.0);
  EXPECT_EQ(t.timeline[0].gradient_c, 0.0);
  EXPECT_EQ(t.timeline[1].at_s, 600.0);
  EXPECT_EQ(t.timeline[1].gradient_azimuth_deg, 40.0);
  // An empty timeline: the reference temperature throughout.
  EXPECT_TRUE(parse("loads:\n  thermal: {timeline: []}\n").loads.thermal.timeline.empty());
}

TEST(PlantConfig, NodeApiReadsItsKeysOfALargerConfig) {
  const YAML::Node root = YAML::Load("profile: ideal\ncanopen: {node_ids: [1, 2]}\nfaults: []\n");
  const PlantParams p = parse_plant_model_node(root, "whole.yaml", {"canopen", "faults"});
  EXPECT_EQ(p.profile, "ideal");
  EXPECT_THROW(parse_plant_model_node(root, "whole.yaml", {"canopen"}), PlantConfigError);
  EXPECT_EQ(parse_plant_model_node(YAML::Node(), "none.yaml").profile, "typical");
}

struct BadCase {
  const char* name;
  const char* yaml;
  const char* message;  // expected substring
};

const std::vector<BadCase> kBad = {
    {"unknown_key", "drives:\n  backlsh_arcmin: 3\n",
     "plant.yaml:2: drives.backlsh_arcmin: unknown key (expected one of: gear_ratio,"},
    {"not_a_number", "drives:\n  legs:\n    - {}\n    - {backlash_arcmin: abc}\n    - {}\n",
     "plant.yaml:4: drives.legs[1].backlash_arcmin: expected a number in [0, 120], got \"abc\""},
    {"quoted_number", "loads:\n  wind:\n    mean_speed_m_s: \"5\"\n",
     "plant.yaml:3: loads.wind.mean_speed_m_s: expected a number in [0, 60], got \"5\" (a quoted "
     "string)"},
    {"out_of_range", "sensors:\n  upper_encoder:\n    resolution_bits: 20\n",
     "plant.yaml:3: sensors.upper_encoder.resolution_bits: expected an integer in [12, 19], got "
     "\"20\""},
    {"not_an_integer", "physics:\n  step_ns: 1e6\n",
     "plant.yaml:2: physics.step_ns: expected an integer in [1000, 100000000], got \"1e6\""},
    {"legs_length", "drives:\n  legs: [{}, {}]\n",
     "plant.yaml:2: drives.legs: expected a list of exactly 3 entries (legs 1, 2, 3), got a list "
     "of 2 items"},
    {"list_length", "loads:\n  payload:\n    com_upper_m: [0, 0]\n",
     "plant.yaml:3: loads.payload.com_upper_m: expected a list of 3 numbers, got a list of 2 "
     "items"},
    {"list_item", "loads:\n  payload:\n    com_upper_m:\n      - 0\n      - x\n      - 0\n",
     "plant.yaml:5: loads.payload.com_upper_m[1]: expected a number in [-10, 10], got \"x\""},
    {"unknown_profile", "\nprofile: pristine\n",
     "plant.yaml:2: profile: expected one of: ideal, typical, worn, misassembled, got "
     "\"pristine\""},
    {"duplicate", "drives:\n  gear_ratio: 50\n  gear_ratio: 60\n",
     "plant.yaml:3: drives.gear_ratio: duplicate key (first given on line 2)"},
    {"top_level", "physics: {}\ndrivez: {}\n",
     "plant.yaml:2: drivez: unknown key (expected one of: profile, ideal_mount, physics, drives, "
     "sensors, loads, site, geometry)"},
    {"section_type", "sensors: 3\n", "plant.yaml:1: sensors: expected a mapping, got \"3\""},
    {"draw_order", "physics:\n  geometry_draw: {min_fraction: 2, max_fraction: 1}\n",
     "plant.yaml:2: physics.geometry_draw: expected min_fraction <= max_fraction, got 2 > 1"},
    {"cross_field", "physics: {}\ndrives:\n  min_joint_rad: 1.0\n  max_joint_rad: 0.5\n",
     "plant.yaml:2: drives[0]: DriveParams.min_joint_rad: must be finite and below "
     "max_joint_rad"},
    {"cross_field_physics", "physics:\n  substeps: 3\n",
     "plant.yaml:1: physics.substeps: must divide step_ns"},
    {"syntax", "drives:\n  gear_ratio: [1, 2\n", "plant.yaml:3: YAML syntax error"},
    {"clearance_range", "physics:\n  joint_clearance:\n    tolerance_m: 0.01\n",
     "plant.yaml:3: physics.joint_clearance.tolerance_m: expected a number in [0, 0.001], got "
     "\"0.01\""},
    {"compliance_key", "physics:\n  compliance: {link_bending: 1e-6}\n",
     "plant.yaml:2: physics.compliance.link_bending: unknown key (expected one of: "
     "link_bending_m_per_N, link_axial_m_per_N, reflector_rad_per_Nm)"},
    {"flag", "sensors:\n  draw_encoder_phases: 1\n",
     "plant.yaml:2: sensors.draw_encoder_phases: expected true or false, got \"1\""},
    {"timeline_order",
     "loads:\n  thermal:\n    timeline:\n      - {at_s: 600}\n      - {at_s: 100, uniform_c: 30}\n",
     "plant.yaml:5: loads.thermal.timeline[1]: expected at_s >= 600 (the point before), got 100"},
    {"timeline_at", "loads:\n  thermal:\n    timeline: [{uniform_c: 30}]\n",
     "plant.yaml:3: loads.thermal.timeline[0]: expected a mapping with at_s, got a mapping"},
    {"timeline_temperature", "loads:\n  thermal:\n    timeline: [{at_s: 0, uniform_c: 300}]\n",
     "plant.yaml:3: loads.thermal.timeline[0].uniform_c: expected a number in [-60, 100], got "
     "\"300\""},
    {"mounting_range", "sensors:\n  upper_encoder:\n    legs: [{}, {mounting_tilt_rad: 0.2}, {}]\n",
     "plant.yaml:3: sensors.upper_encoder.legs[1].mounting_tilt_rad: expected a number in [0, "
     "0.1], got \"0.2\""},
};

class BadConfig : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadConfig, NamesFileLineAndField) {
  try {
    (void)parse(GetParam().yaml);
    FAIL() << "expected PlantConfigError";
  } catch (const PlantConfigError& ex) {
    EXPECT_NE(std::string(ex.what()).find(GetParam().message), std::string::npos)
        << "message: " << ex.what();
  }
}

INSTANTIATE_TEST_SUITE_P(PlantConfig, BadConfig, ::testing::ValuesIn(kBad),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(PlantConfig, ReadsAFileWithItsGeometrySection) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("zenith_plant_model_test_" + std::to_string(::getpid()) + ".yaml");
  {
    std::ofstream out(path);
    out << "profile: misassembled\ngeometry:\n  link_length_m: 0.31\n"
           "  legs:\n    - {lower_link_error_m: 1e-4}\n    - {}\n    - {}\n";
  }
  const PlantModelConfig c = load_plant_model_file(path);
  std::filesystem::remove(path);
  EXPECT_EQ(c.params.profile, "misassembled");
  EXPECT_EQ(c.geometry.link_length_m, 0.31);
  EXPECT_EQ(c.geometry.errors.legs[0].lower_link_error_m, 1e-4);
  try {
    (void)load_plant_model_file(path);
    FAIL();
  } catch (const PlantConfigError& ex) {
    EXPECT_NE(std::string(ex.what()).find(path.string() + ": cannot open"), std::string::npos);
  }
}

}  // namespace
}  // namespace zenith::plant
