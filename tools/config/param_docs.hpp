// The generated parts of docs pages and example files: a parameter table's rows as Markdown,
// the markers around each generated part, and the rewrite or check of a file (the tools
// zenith-acu-config-docs and zenith-plant-config-docs).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "tools/config/param_table.hpp"

namespace zenith::config::params {

/// "| key | unit / range | default | meaning |" and one line per row.
std::string docs_table(const std::vector<DocRow>& rows);

/// `text` with the lines between the line `begin` and the line `end` replaced by `content`.
/// Throws std::runtime_error when a marker is missing.
std::string replace_between(std::string_view text, std::string_view begin, std::string_view end,
                            std::string_view content);

/// The markers around the generated part named `name` in Markdown and in YAML.
std::string markdown_begin(std::string_view name);
std::string markdown_end(std::string_view name);
std::string yaml_begin(std::string_view name);
std::string yaml_end(std::string_view name);

/// The whole text of the file at `path`. Throws std::runtime_error when it cannot be read.
std::string read_text(const std::string& path);

/// Rewrites the file at `path` as `generate` gives it from its text (with `check`: only says
/// so on stderr). Returns whether it was already so. Throws std::runtime_error on I/O errors.
bool update_generated(const std::string& path, std::string (*generate)(std::string_view),
                      bool check);

}  // namespace zenith::config::params
