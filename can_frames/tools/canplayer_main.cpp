// zenith-canplayer BUS FILE [--map OLD=NEW ...] [--iface NAME] [--speed X]
// Replays a candump -L log onto a bus with the recorded timing, on absolute deadlines of the
// bus clock (so it also works in virtual time). Malformed lines are reported with their line
// numbers and skipped; unknown identifiers are sent as they are.
#include <CLI/CLI.hpp>

#include <cstdio>

#include "can_frames/bus/bus.hpp"
#include "can_frames/log/log_reader.hpp"
#include "tools/cli/parse_command_line.hpp"

int main(int argc, char** argv) {
  CLI::App app{"zenith-canplayer: replay a candump -L log onto a bus"};
  std::string uri, path, only_iface;
  std::vector<std::string> maps;
  double speed = 1.0;
  app.add_option("BUS", uri, "socketcan:IFACE or sim:PATH")->required();
  app.add_option("FILE", path, "candump -L log")->required();
  app.add_option("--map", maps, "rename an interface on read, OLD=NEW (OLD may be *)");
  app.add_option("--iface", only_iface, "replay only the frames of this (renamed) interface");
  app.add_option("--speed", speed, "replay speed factor (2 = twice as fast)")
      ->capture_default_str();
  if (const auto exit = zenith::cli::parse_command_line(app, argc, argv, "zenith-canplayer")) {
    return *exit;
  }
  if (!(speed > 0.0)) {
    std::fprintf(stderr, "zenith-canplayer: --speed must be positive\n");
    return 2;
  }
  zenith::can::LogReaderOptions options;
  for (const std::string& m : maps) {
    const auto eq = m.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == m.size()) {
      std::fprintf(stderr, "zenith-canplayer: --map '%s': expected OLD=NEW\n", m.c_str());
      return 2;
    }
    options.interface_map.add(m.substr(0, eq), m.substr(eq + 1));
  }
  zenith::can::LogContents log;
  try {
    log = zenith::can::read_log_file(path, options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "zenith-canplayer: %s\n", e.what());
    return 2;
  }
  for (const auto& e : log.errors) {
    std::fprintf(stderr, "zenith-canplayer: %s:%zu: %s (skipped)\n", path.c_str(), e.line_number,
                 e.message.c_str());
  }
  if (log.malformed_lines > log.errors.size()) {
    std::fprintf(stderr, "zenith-canplayer: %zu more malformed lines not shown\n",
                 log.malformed_lines - log.errors.size());
  }
  std::uint64_t sent = 0, failed = 0;
  try {
    zenith::can::BusOptions bus_options;
    bus_options.client_name = "canplayer";
    auto bus = zenith::can::open_bus(uri, bus_options);
    const std::int64_t start_ns = bus->clock().now_ns();
    std::int64_t first_ns = 0;
    bool first = true;
    for (const auto& r : log.records) {
      if (!only_iface.empty() && r.iface != only_iface) continue;
      if (first) {
        first_ns = r.t_ns;
        first = false;
      }
      const auto offset = static_cast<std::int64_t>(static_cast<double>(r.t_ns - first_ns) / speed);
      bus->clock().sleep_until(start_ns + offset);
      if (bus->send(r.frame) == zenith::can::BusStatus::kOk) {
        ++sent;
      } else {
        ++failed;
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "zenith-canplayer: %s\n", e.what());
    return 2;
  }
  std::fprintf(stderr,
               "zenith-canplayer: %llu frames sent, %llu refused, %zu malformed lines skipped\n",
               static_cast<unsigned long long>(sent), static_cast<unsigned long long>(failed),
               log.malformed_lines);
  return failed == 0 ? 0 : 1;
}
