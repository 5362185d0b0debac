// docs/plant.md's parameter tables are what the plant's parameter tables give: a key, range or
// default changed in a table and not regenerated (zenith-plant-config-docs) fails here.
#include "plant/physics/plant_config_docs.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "plant/physics/plant_config.hpp"
#include "tools/config/param_docs.hpp"

namespace zenith::plant {
namespace {

using ::testing::HasSubstr;

std::string table(std::string_view section) {
  return config::params::docs_table(plant_rows(section, profile("typical")));
}

TEST(PlantConfigDocs, DocsTablesAreTheTables) {
  const std::string docs = config::params::read_text(ZENITH_PLANT_DOCS);
  ASSERT_FALSE(docs.empty());
  EXPECT_EQ(generated_plant_docs(docs), docs)
      << "docs/plant.md differs from the plant's parameter tables: run zenith-plant-config-docs";
}

TEST(PlantConfigDocs, RowsComeFromOneDeclaration) {
  EXPECT_THAT(table("drives"), HasSubstr("| `backlash_arcmin` | 0..120 arcmin | 3 |"));
  EXPECT_THAT(table("drives"),
              HasSubstr("| `transmission_error_arcsec` | 2 numbers, each 0..3600 arcsec | [20, "
                        "10] |"));
  EXPECT_THAT(table("physics"), HasSubstr("| `joint_clearance.draw` |"));
  EXPECT_THAT(table("sensors"), HasSubstr("| `upper_encoder.resolution_bits` | 12..19 bit | 16 |"));
  EXPECT_THAT(table("site"), HasSubstr("| `latitude_deg` | -90..90 ° | absent |"));
  EXPECT_THAT(table("loads"), HasSubstr("| `thermal.timeline[].gradient_c` | 0..50 K | 2 |"));
  EXPECT_THROW(plant_rows("geometry", profile("typical")), std::invalid_argument);
}

// Every key of a table is one the reader takes, within the range the table gives.
TEST(PlantConfigDocs, TheReaderTakesTheTablesRanges) {
  EXPECT_EQ(parse_plant_model_string("drives: {backlash_arcmin: 120}\n", "plant.yaml")
                .params.drives[2]
                .backlash_arcmin,
            120.0);
  try {
    (void)parse_plant_model_string("site: {heading_tolerance_deg: 10.5}\n", "plant.yaml");
    ADD_FAILURE() << "no error";
  } catch (const PlantConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "plant.yaml:1: site.heading_tolerance_deg: expected a number in [0, 10], got "
                 "\"10.5\"");
  }
}

TEST(PlantConfigDocs, MissingMarkersAreErrors) {
  EXPECT_THROW(generated_plant_docs("no markers\n"), std::runtime_error);
}

}  // namespace
}  // namespace zenith::plant
