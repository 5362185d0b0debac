// zenith-plant-config-docs DOCS.md: rewrites the generated parameter tables of docs/plant.md from
// the plant's parameter tables (the model's, plant_config_docs.hpp, the RF sections',
// plant/rf/rf_param_tables.hpp, and the process file's, setup_param_tables.hpp); --check only
// says whether they differ (exit 1).
#include <fmt/format.h>

#include <cstring>
#include <exception>

#include "plant/core/setup_param_tables.hpp"
#include "tools/config/param_docs.hpp"

int main(int argc, char** argv) {
  const bool check = argc == 3 && std::strcmp(argv[1], "--check") == 0;
  if (argc != 2 && !check) {
    fmt::print(stderr, "usage: zenith-plant-config-docs [--check] DOCS.md\n");
    return 2;
  }
  try {
    const bool same = zenith::config::params::update_generated(
        argv[check ? 2 : 1], zenith::plant::params::generated_plant_page, check);
    return check && !same ? 1 : 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "zenith-plant-config-docs: {}\n", e.what());
    return 2;
  }
}
