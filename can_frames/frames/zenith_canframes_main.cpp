// zenith-canframes: writes the DBC file and the frame reference from the frame table.
//   zenith-canframes --dbc can_frames/zenith.dbc --doc docs/can-frames.md
// Both describe the default node map and scaling (can_config.hpp).
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <fstream>
#include <string>

#include "can_frames/frames/can_config.hpp"
#include "can_frames/frames/dbc_writer.hpp"
#include "can_frames/frames/doc_writer.hpp"

namespace {

bool write_file(const std::string& path, const std::string& text) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file << text;
  file.close();
  if (!file) {
    fmt::print(stderr, "zenith-canframes: cannot write {}\n", path);
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Writes the CANopen DBC file and the frame reference from Zenith's frame table"};
  std::string dbc_path, doc_path;
  app.add_option("--dbc", dbc_path, "DBC file to write (can_frames/zenith.dbc)");
  app.add_option("--doc", doc_path, "Markdown frame reference to write (docs/can-frames.md)");
  CLI11_PARSE(app, argc, argv);
  if (dbc_path.empty() && doc_path.empty()) {
    fmt::print(stderr, "zenith-canframes: nothing to do: give --dbc and/or --doc\n");
    return 2;
  }
  try {
    const zenith::can::CanConfig& config = zenith::can::kDefaultCanConfig;
    if (!dbc_path.empty() && !write_file(dbc_path, zenith::can::dbc_text(config.nodes))) return 1;
    if (!doc_path.empty() && !write_file(doc_path, zenith::can::frame_reference_markdown(config))) {
      return 1;
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "zenith-canframes: {}\n", e.what());
    return 1;
  }
  return 0;
}
