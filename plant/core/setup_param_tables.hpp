// The keys of the plant process file's own sections (plant_setup.hpp), declared once: key, unit,
// range, meaning and field (tools/config/param_table.hpp). The reader takes its ranges from here
// and docs/plant.md's canopen: and truth: tables are generated from here, its geometry: table
// from plant/kinematics/geometry_param_tables.hpp (zenith-plant-config-docs).
#pragma once

#include <array>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "plant/core/plant_setup.hpp"
#include "tools/config/param_table.hpp"

namespace zenith::plant::params {

using namespace config::params;  // the table mechanism

/// canopen: the power-on values of the slaves' objects.
std::span<const Param<CanopenSettings>> canopen_params();
/// truth: the ground truth's rate.
std::span<const Param<PlantSetup>> truth_params();

/// The sections of the process file with a generated table, in the page's order.
inline constexpr std::array<std::string_view, 3> kSetupSections = {"geometry", "canopen", "truth"};

/// The rows of docs/plant.md's table of `section` (geometry, canopen, truth) with the values of
/// `s`; throws std::invalid_argument for another name.
std::vector<DocRow> setup_rows(std::string_view section, const PlantSetup& s);

/// The page with all its generated tables (the plant model's, the RF sections' and the process
/// file's) as the tables give them.
std::string generated_plant_page(std::string_view docs_text);

}  // namespace zenith::plant::params
