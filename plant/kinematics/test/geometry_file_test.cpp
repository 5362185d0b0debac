// Tests of the geometry file reader: valid files (including the shipped example), every class of
// error with its file:line: field message, and embedding the section in a larger config.
#include "plant/kinematics/geometry_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <type_traits>

#include "plant/kinematics/nominal_geometry.hpp"

namespace zenith::plant {
namespace {

static_assert(std::is_base_of_v<std::runtime_error, GeometryFileError>);

std::string error_of(const std::string& text, const std::string& name = "geom.yaml") {
  try {
    (void)parse_geometry_string(text, name);
  } catch (const GeometryFileError& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(PlantGeometryFile, ShippedExampleLoads) {
  const GeometryConfig c =
      load_geometry_file(std::filesystem::path(ZENITH_PLANT_CONFIG_DIR) / "geometry_example.yaml");
  // The example states the defaults of nominal_geometry.hpp.
  EXPECT_EQ(c.hinge_radius_m, nominal::kHingeRadius_m);
  EXPECT_EQ(c.link_length_m, nominal::kLinkLength_m);
  EXPECT_EQ(c.platform_separation_m, nominal::kPlatformSeparation_m);
  EXPECT_DOUBLE_EQ(c.errors.legs[0].lower_link_error_m, 0.00005);
  EXPECT_DOUBLE_EQ(c.errors.legs[1].lower_hinge_offset_m.x(), 0.00002);
  EXPECT_DOUBLE_EQ(c.errors.legs[1].lower_hinge_offset_m.y(), -0.00001);
  EXPECT_DOUBLE_EQ(c.errors.legs[1].upper_axis_tilt_rad[0], 0.0005);
  EXPECT_DOUBLE_EQ(c.errors.boresight_offset_rad[0], 0.0002);
  EXPECT_DOUBLE_EQ(c.errors.boresight_offset_rad[1], -0.0001);
  EXPECT_EQ(c.errors.legs[2].upper_link_error_m, 0.0);
  EXPECT_NO_THROW((void)c.geometry());
}

TEST(PlantGeometryFile, EmptySectionIsNominal) {
  for (const char* text : {"geometry: {}\n", "geometry:\n", "geometry:\n  legs:\n"}) {
    const GeometryConfig c = parse_geometry_string(text, "g.yaml");
    EXPECT_EQ(c.hinge_radius_m, nominal::kHingeRadius_m) << text;
    EXPECT_EQ(c.link_length_m, nominal::kLinkLength_m);
    EXPECT_EQ(c.platform_separation_m, nominal::kPlatformSeparation_m);
    const MechanismGeometry g = c.geometry();
    const MechanismGeometry n = MechanismGeometry::nominal();
    for (int i = 0; i < kNumLegs; ++i) {
      EXPECT_EQ(g.leg(i).lower_hinge_m, n.leg(i).lower_hinge_m);
      EXPECT_EQ(g.leg(i).upper_axis, n.leg(i).upper_axis);
    }
  }
}

TEST(PlantGeometryFile, EveryFieldIsRead) {
  const GeometryConfig c = parse_geometry_string(R"(geometry:
  hinge_radius_m: 0.12
  link_length_m: 0.09
  platform_separation_m: 0.03
  lower_hinge_radius_error_m: 1e-4
  upper_hinge_radius_error_m: -2e-4
  boresight_offset_rad: [0.001, -0.002]
  legs:
    - lower_hinge_offset_m: [1e-5, 2e-5, 3e-5]
      upper_hinge_offset_m: [-1e-5, -2e-5, -3e-5]
      lower_axis_tilt_rad: [0.001, 0.002]
      upper_axis_tilt_rad: [-0.001, -0.002]
      lower_link_error_m: +4e-5
      upper_link_error_m: -5e-5
    - {}
    -
)",
                                                 "full.yaml");
  EXPECT_EQ(c.hinge_radius_m, 0.12);
  EXPECT_EQ(c.link_length_m, 0.09);
  EXPECT_EQ(c.platform_separation_m, 0.03);
  EXPECT_EQ(c.errors.lower_hinge_radius_error_m, 1e-4);
  EXPECT_EQ(c.errors.upper_hinge_radius_error_m, -2e-4);
  EXPECT_EQ(c.errors.boresight_offset_rad, Eigen::Vector2d(0.001, -0.002));
  const LegErrors& l = c.errors.legs[0];
  EXPECT_EQ(l.lower_hinge_offset_m, Eigen::Vector3d(1e-5, 2e-5, 3e-5));
  EXPECT_EQ(l.upper_hinge_offset_m, Eigen::Vector3d(-1e-5, -2e-5, -3e-5));
  EXPECT_EQ(l.lower_axis_tilt_rad, Eigen::Vector2d(0.001, 0.002));
  EXPECT_EQ(l.upper_axis_tilt_rad, Eigen::Vector2d(-0.001, -0.002));
  EXPECT_EQ(l.lower_link_error_m, 4e-5);
  EXPECT_EQ(l.upper_link_error_m, -5e-5);
  EXPECT_EQ(c.errors.legs[1].lower_link_error_m, 0.0);
  const MechanismGeometry g = c.geometry();
  EXPECT_DOUBLE_EQ(g.leg(0).lower_link_m, 0.09 + 4e-5);
  EXPECT_DOUBLE_EQ(g.leg(0).lower_hinge_m.x(), 0.12 + 1e-4 + 1e-5);
}

TEST(PlantGeometryFile, MessageFormatOfTheBrief) {
  EXPECT_EQ(error_of(R"(# plant geometry
geometry:
  hinge_radius_m: 0.1
  legs:
    - {}
    - upper_link_error_m: 0.0
      lower_link_error_m: abc
    - {}
)"),
            "geom.yaml:7: geometry.legs[1].lower_link_error_m: expected a number, got \"abc\"");
}

struct ErrorCase {
  const char* name;
  const char* yaml;
  const char* message;  // expected prefix of the error message
};

void PrintTo(const ErrorCase& c, std::ostream* os) { *os << c.name; }

class PlantGeometryFileErrors : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(PlantGeometryFileErrors, NamesFileLineAndField) {
  const ErrorCase& c = GetParam();
  const std::string message = error_of(c.yaml, "t.yaml");
  EXPECT_EQ(message.rfind(c.message, 0), 0u) << "got: " << message;
}

INSTANTIATE_TEST_SUITE_P(
    AllClasses, PlantGeometryFileErrors,
    ::testing::Values(
        ErrorCase{"unknown_key", "geometry:\n  hinge_radius: 0.1\n",
                  "t.yaml:2: geometry.hinge_radius: unknown key (expected one of: hinge_radius_m"},
        ErrorCase{"unknown_leg_key",
                  "geometry:\n  legs:\n    - {}\n    - lower_link_eror_m: 0\n    - {}\n",
                  "t.yaml:4: geometry.legs[1].lower_link_eror_m: unknown key"},
        ErrorCase{"unknown_root_key", "geometry: {}\nplant: {}\n",
                  "t.yaml:2: plant: unknown key (expected one of: geometry)"},
        ErrorCase{"missing_root_key", "plant_geometry:\n  x: 1\n",
                  "t.yaml:1: plant_geometry: unknown key"},
        ErrorCase{"empty_document", "",
                  "t.yaml:1: <root>: expected a mapping with the key 'geometry', got nothing"},
        ErrorCase{"root_is_a_list", "- 1\n- 2\n",
                  "t.yaml:1: <root>: expected a mapping with the key 'geometry', got a list of 2"},
        ErrorCase{"section_is_a_number", "geometry: 3\n",
                  "t.yaml:1: geometry: expected a mapping, got \"3\""},
        ErrorCase{"wrong_type_string", "geometry:\n  link_length_m: long\n",
                  "t.yaml:2: geometry.link_length_m: expected a number, got \"long\""},
        ErrorCase{"quoted_number", "geometry:\n  link_length_m: \"0.08\"\n",
                  "t.yaml:2: geometry.link_length_m: expected a number, got \"0.08\" (a quoted "
                  "string)"},
        ErrorCase{"list_for_number", "geometry:\n  link_length_m: [0.08]\n",
                  "t.yaml:2: geometry.link_length_m: expected a number, got a list of 1 item"},
        ErrorCase{"null_number", "geometry:\n  link_length_m:\n",
                  "t.yaml:2: geometry.link_length_m: expected a number, got nothing (null)"},
        ErrorCase{"trailing_garbage", "geometry:\n  link_length_m: 0.08m\n",
                  "t.yaml:2: geometry.link_length_m: expected a number, got \"0.08m\""},
        ErrorCase{"non_finite", "geometry:\n  link_length_m: .nan\n",
                  "t.yaml:2: geometry.link_length_m: expected a number, got \".nan\""},
        ErrorCase{"overflow", "geometry:\n  link_length_m: 1e999\n",
                  "t.yaml:2: geometry.link_length_m: expected a number, got \"1e999\""},
        ErrorCase{"legs_too_short", "geometry:\n  legs:\n    - {}\n    - {}\n",
                  "t.yaml:3: geometry.legs: expected a list of exactly 3 legs, got a list of 2 "
                  "items"},
        ErrorCase{"legs_not_a_list", "geometry:\n  legs: {a: 1}\n",
                  "t.yaml:2: geometry.legs: expected a list of exactly 3 legs, got a mapping"},
        ErrorCase{"leg_not_a_mapping", "geometry:\n  legs: [1, {}, {}]\n",
                  "t.yaml:2: geometry.legs[0]: expected a mapping, got \"1\""},
        ErrorCase{"offset_too_short",
                  "geometry:\n  legs:\n    - lower_hinge_offset_m: [0, 0]\n    - {}\n    - {}\n",
                  "t.yaml:3: geometry.legs[0].lower_hinge_offset_m: expected a list of 3 "
                  "numbers, got a list of 2 items"},
        ErrorCase{"offset_element",
                  "geometry:\n  legs:\n    - {}\n    - {}\n    - upper_hinge_offset_m:\n"
                  "        - 0\n        - x\n        - 0\n",
                  "t.yaml:7: geometry.legs[2].upper_hinge_offset_m[1]: expected a number, got "
                  "\"x\""},
        ErrorCase{"tilt_too_long", "geometry:\n  boresight_offset_rad: [0, 0, 0]\n",
                  "t.yaml:2: geometry.boresight_offset_rad: expected a list of 2 numbers, got a "
                  "list of 3 items"},
        ErrorCase{"tilt_too_large", "geometry:\n  boresight_offset_rad: [0, 0.9]\n",
                  "t.yaml:2: geometry.boresight_offset_rad[1]: expected a small angle"},
        ErrorCase{"negative_radius", "geometry:\n  link_length_m: 0.1\n  hinge_radius_m: -1\n",
                  "t.yaml:3: geometry.hinge_radius_m: expected a positive radius, got -1"},
        ErrorCase{"separation_too_large",
                  "geometry:\n  link_length_m: 0.08\n  platform_separation_m: 0.2\n",
                  "t.yaml:3: geometry.platform_separation_m: expected 0 < value < 2 * "
                  "link_length_m = 0.16, got 0.2"},
        ErrorCase{"link_error_too_negative",
                  "geometry:\n  legs:\n    - {}\n    - {}\n    - upper_link_error_m: -0.09\n"
                  "  link_length_m: 0.08\n  platform_separation_m: 0.03\n",
                  "t.yaml:5: geometry.legs[2].upper_link_error_m: expected a value > "
                  "-link_length_m = -0.08, got -0.09"},
        ErrorCase{"radius_error_too_negative", "geometry:\n  upper_hinge_radius_error_m: -0.2\n",
                  "t.yaml:2: geometry.upper_hinge_radius_error_m: expected a value > "
                  "-hinge_radius_m = -0.1, got -0.2"},
        ErrorCase{"duplicate_key",
                  "geometry:\n  link_length_m: 0.08\n  hinge_radius_m: 0.1\n  link_length_m: "
                  "0.09\n",
                  "t.yaml:4: geometry.link_length_m: duplicate key (first given on line 2)"},
        ErrorCase{"bad_syntax_unclosed_flow", "geometry:\n  legs: [{}, {},\n",
                  "t.yaml:3: YAML syntax error: "},
        ErrorCase{"bad_syntax_indent", "geometry:\n  hinge_radius_m: 0.1\n link_length_m: 0.08\n",
                  "t.yaml:3: YAML syntax error: "}),
    [](const ::testing::TestParamInfo<ErrorCase>& param_info) {
      return std::string(param_info.param.name);
    });

TEST(PlantGeometryFile, FileErrorsNameThePath) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const std::filesystem::path file = dir / "zenith_geometry_file_test.yaml";
  {
    std::ofstream out(file);
    out << "geometry:\n  legs:\n    - {}\n    - {}\n    - {lower_axis_tilt_rad: [0, bad]}\n";
  }
  try {
    (void)load_geometry_file(file);
    FAIL() << "no error";
  } catch (const GeometryFileError& e) {
    EXPECT_EQ(std::string(e.what()), file.string() +
                                         ":5: geometry.legs[2].lower_axis_tilt_rad[1]: expected "
                                         "a number, got \"bad\"");
  }
  std::filesystem::remove(file);
  try {
    (void)load_geometry_file(dir / "zenith_no_such_geometry.yaml");
    FAIL() << "no error";
  } catch (const GeometryFileError& e) {
    EXPECT_NE(std::string(e.what()).find("zenith_no_such_geometry.yaml: cannot open"),
              std::string::npos)
        << e.what();
  }
}

TEST(PlantGeometryFile, SectionEmbedsInALargerConfig) {
  const YAML::Node root = YAML::Load(R"(plant:
  rate_hz: 1000
  geometry:
    hinge_radius_m: 0.1
    legs: [{}, {lower_link_error_m: 1e-5}, {}]
)");
  const GeometryConfig c =
      parse_geometry_node(root["plant"]["geometry"], "plant.yaml", "plant.geometry");
  EXPECT_EQ(c.errors.legs[1].lower_link_error_m, 1e-5);
  const YAML::Node bad = YAML::Load("plant:\n  geometry:\n    hinge_radius_m: x\n");
  try {
    (void)parse_geometry_node(bad["plant"]["geometry"], "plant.yaml", "plant.geometry");
    FAIL() << "no error";
  } catch (const GeometryFileError& e) {
    EXPECT_EQ(std::string(e.what()),
              "plant.yaml:3: plant.geometry.hinge_radius_m: expected a number, got \"x\"");
  }
}

}  // namespace
}  // namespace zenith::plant
