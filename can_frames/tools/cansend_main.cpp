// zenith-cansend BUS ID#DATA [ID#DATA ...]
// Sends frames given in can-utils' grammar (123#DEADBEEF, 12345678#00, 123#R).
#include <CLI/CLI.hpp>

#include <cstdio>

#include "can_frames/bus/bus.hpp"
#include "can_frames/log/frame_text.hpp"
#include "tools/cli/parse_command_line.hpp"

int main(int argc, char** argv) {
  CLI::App app{"zenith-cansend: send frames"};
  std::string uri;
  std::vector<std::string> texts;
  app.add_option("BUS", uri, "socketcan:IFACE or sim:PATH")->required();
  app.add_option("FRAME", texts, "ID#DATA, e.g. 185#45230100")->required();
  if (const auto exit = zenith::cli::parse_command_line(app, argc, argv, "zenith-cansend")) {
    return *exit;
  }
  std::vector<zenith::can::CanFrame> frames;
  for (std::size_t i = 0; i < texts.size(); ++i) {
    zenith::can::CanFrame f;
    std::string error;
    if (!zenith::can::parse_frame(texts[i], f, &error)) {
      std::fprintf(stderr, "zenith-cansend: frame %zu '%s': %s\n", i + 1, texts[i].c_str(),
                   error.c_str());
      return 2;
    }
    frames.push_back(f);
  }
  try {
    zenith::can::BusOptions options;
    options.client_name = "cansend";
    auto bus = zenith::can::open_bus(uri, options);
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const zenith::can::BusStatus s = bus->send(frames[i]);
      if (s != zenith::can::BusStatus::kOk) {
        std::fprintf(stderr, "zenith-cansend: %s: frame %zu: %s\n", uri.c_str(), i + 1,
                     zenith::can::to_string(s));
        return 1;
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "zenith-cansend: %s\n", e.what());
    return 2;
  }
  return 0;
}
