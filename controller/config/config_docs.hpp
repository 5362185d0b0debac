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
/// The same for supervision: and loop:.
std::string supervision_docs_table();
std::string supervision_example_yaml();
std::string loop_docs_table();
std::string loop_example_yaml();

/// `text` with the lines between the line `begin` and the line `end` replaced by `content`.
/// Throws std::runtime_error when a marker is missing.
std::string replace_between(std::string_view text, std::string_view begin, std::string_view end,
                            std::string_view content);

/// The markers around the generated part named `name` in Markdown and in YAML.
std::string markdown_begin(std::string_view name);
std::string markdown_end(std::string_view name);
std::string yaml_begin(std::string_view name);
std::string yaml_end(std::string_view name);

/// The docs page and the example file as the tables give them.
std::string generated_docs(std::string_view docs_text);
std::string generated_example(std::string_view example_text);

}  // namespace zenith::ctl
