// zenith-acu-config-docs DOCS.md EXAMPLE.yaml: rewrites the generated parts of the docs page and
// the example file from the parameter tables (config_docs.hpp); --check only says whether they
// differ (exit 1).
#include <fmt/format.h>

#include <cstring>
#include <exception>
#include <string>

#include "controller/config/config_docs.hpp"
#include "tools/config/param_docs.hpp"

int main(int argc, char** argv) {
  const bool check = argc == 4 && std::strcmp(argv[1], "--check") == 0;
  if (argc != 3 && !check) {
    fmt::print(stderr, "usage: zenith-acu-config-docs [--check] DOCS.md EXAMPLE.yaml\n");
    return 2;
  }
  try {
    const int first = check ? 2 : 1;
    const bool docs_same =
        zenith::config::params::update_generated(argv[first], zenith::ctl::generated_docs, check);
    const bool example_same = zenith::config::params::update_generated(
        argv[first + 1], zenith::ctl::generated_example, check);
    return check && !(docs_same && example_same) ? 1 : 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "zenith-acu-config-docs: {}\n", e.what());
    return 2;
  }
}
