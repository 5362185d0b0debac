// docs/plant.md's parameter tables, from the tables of plant_param_tables.hpp with the typical
// profile's values: written by zenith-plant-config-docs and checked by a test, so that the page
// cannot drift from the reader.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "plant/physics/plant_params.hpp"
#include "tools/config/param_table.hpp"

namespace zenith::plant {

/// The sections with a generated table, in the page's order.
inline constexpr std::array<std::string_view, 5> kDocumentedSections = {"physics", "drives",
                                                                        "sensors", "loads", "site"};

/// The rows of `section` (one of kDocumentedSections) with the values of `p`, keys below the
/// section ("joint_clearance.tolerance_m"). Throws std::invalid_argument for another name.
std::vector<config::params::DocRow> plant_rows(std::string_view section, const PlantParams& p);

/// The page with its generated tables as the tables give them (markers as in
/// tools/config/param_docs.hpp, named "plant <section>").
std::string generated_plant_docs(std::string_view docs_text);

}  // namespace zenith::plant
