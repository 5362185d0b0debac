// zenith-candump BUS [--log FILE] [--decode] [--iface NAME] [--count N] [--duration-s S]
// Prints every frame on the bus in candump -L format (`(1700000000.123456) can0 185#45230100`),
// optionally decoded into named signals, and/or writes them to a log file. On the built-in bus
// it joins as an observer, so it never holds back virtual time. Timestamps are the bus clock.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdio>
#include <memory>
#include <optional>

#include "can_frames/bus/bus.hpp"
#include "can_frames/frames/describe.hpp"
#include "can_frames/log/log_line.hpp"
#include "can_frames/log/log_writer.hpp"
#include "tools/cli/parse_command_line.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"zenith-candump: show and log the frames on a bus"};
  std::string uri, log_path, iface;
  bool decode = false;
  std::uint64_t count = 0;
  double duration_s = 0;
  app.add_option("BUS", uri, "socketcan:IFACE or sim:PATH")->required();
  app.add_option("--log", log_path, "also write the frames to this candump -L log file");
  app.add_flag("--decode", decode, "append the decoded signals (CANopen frame table)");
  app.add_option("--iface", iface, "interface name written in log lines (default: from BUS)");
  app.add_option("--count", count, "stop after this many frames");
  app.add_option("--duration-s", duration_s, "stop after this long on the bus clock");
  if (const auto exit = zenith::cli::parse_command_line(app, argc, argv, "zenith-candump")) {
    return *exit;
  }
  if (iface.empty()) iface = uri.starts_with("socketcan:") ? uri.substr(10) : "sim0";
  std::unique_ptr<zenith::can::Bus> bus;
  std::optional<zenith::can::LogWriter> writer;
  try {
    zenith::can::BusOptions options;
    options.client_name = "candump";
    options.observer = true;
    options.receive_error_frames = true;
    bus = zenith::can::open_bus(uri, options);
    if (!log_path.empty()) writer.emplace(std::filesystem::path(log_path));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "zenith-candump: %s\n", e.what());
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const bool to_stdout = log_path.empty() || decode;
  const std::int64_t start_ns = bus->clock().now_ns();
  std::uint64_t seen = 0;
  while (!g_stop && (count == 0 || seen < count)) {
    zenith::can::TimedFrame f;
    // Short waits so that a signal or the duration ends us promptly.
    const zenith::can::BusStatus s = bus->receive(f, bus->clock().now_ns() + 200'000'000);
    if (s == zenith::can::BusStatus::kTimeout) {
      if (duration_s > 0 &&
          bus->clock().now_ns() - start_ns >= static_cast<std::int64_t>(duration_s * 1e9))
        break;
      continue;
    }
    if (s != zenith::can::BusStatus::kOk) {
      std::fprintf(stderr, "zenith-candump: %s: %s\n", uri.c_str(), zenith::can::to_string(s));
      break;
    }
    ++seen;
    if (writer && !writer->write(f.t_ns, iface, f.frame)) {
      std::fprintf(stderr, "zenith-candump: %s: write failed\n", log_path.c_str());
      return 1;
    }
    if (to_stdout) {
      std::string line = zenith::can::format_log_line(f.t_ns, iface, f.frame);
      if (decode) line += "  " + zenith::can::describe(f.frame, zenith::can::kDefaultNodeMap);
      std::fputs((line + "\n").c_str(), stdout);
    }
  }
  if (writer) writer->flush();
  const zenith::can::BusStats st = bus->stats();
  std::fprintf(stderr, "zenith-candump: %llu frames, %llu lost (overruns)\n",
               static_cast<unsigned long long>(seen),
               static_cast<unsigned long long>(st.rx_overruns));
  return 0;
}
