// The docs tables (docs/acu-config.md) and the example file (examples/acu.yaml) of the parameter
// tables (controller/control/control_params.hpp, acu_params.hpp, canopen_params.hpp): written by
// zenith-acu-config-docs and checked by a test, so that neither can drift from the tables.
#pragma once

#include <string>
#include <string_view>

namespace zenith::ctl {

/// The Markdown table of the canopen: section and its block of the example file.
std::string canopen_docs_table();
std::string canopen_example_yaml();
/// The Markdown table of the control: section, with the defaults of default_acu_config().
std::string control_docs_table();
/// The control: section of the example file, every key at its default.
std::string control_example_yaml();
/// The same for tracking:, supervision: and loop:.
std::string tracking_docs_table();
std::string tracking_example_yaml();
std::string supervision_docs_table();
std::string supervision_example_yaml();
std::string loop_docs_table();
std::string loop_example_yaml();

/// The docs page and the example file as the tables give them.
std::string generated_docs(std::string_view docs_text);
std::string generated_example(std::string_view example_text);

}  // namespace zenith::ctl
