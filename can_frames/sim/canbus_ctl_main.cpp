// zenith-canbus-ctl --socket PATH COMMAND: control a running zenith-canbus.
//   start N                 start virtual time once N participants have joined
//   stats [--json]          per-identifier and per-client statistics, bus load
//   fault ACTION [options]  inject a fault at run time: drop, delay, corrupt (frames matching
//                           --id/--mask, optionally each with --probability P, reproducibly
//                           from --seed N), error-frame, bus-off, babble
//   clear-faults | shutdown
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <system_error>

#include "can_frames/sim/sim_bus.hpp"
#include "tools/cli/parse_command_line.hpp"

namespace {
std::int64_t ms_to_ns(double ms) { return static_cast<std::int64_t>(ms * 1e6); }

// --probability: a fraction 0..1, to whole parts per million.
std::uint32_t parse_probability_ppm(const std::string& text) {
  double p = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, p);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(p)) {
    throw std::invalid_argument(fmt::format(
        "--probability '{}': expected a fraction from 0 to 1, e.g. 0.01 for 1 %", text));
  }
  if (p < 0 || p > 1) {
    throw std::invalid_argument(fmt::format(
        "--probability {}: out of range, expected a fraction from 0 to 1 (0.01 is 1 %)", text));
  }
  const auto ppm = static_cast<std::uint32_t>(std::llround(p * 1e6));
  if (ppm == 0 && p > 0) {
    throw std::invalid_argument(fmt::format(
        "--probability {}: below the resolution of 1 ppm (0.000001); use 0 for no frame", text));
  }
  return ppm;
}

// --seed: an unsigned 64-bit integer, decimal or 0x-prefixed hex.
std::uint64_t parse_seed(const std::string& text) {
  const bool hex = text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X');
  const char* begin = text.data() + (hex ? 2 : 0);
  const char* end = text.data() + text.size();
  std::uint64_t seed = 0;
  const auto [ptr, ec] = std::from_chars(begin, end, seed, hex ? 16 : 10);
  if (text.empty() || ptr != end || ec != std::errc()) {
    throw std::invalid_argument(fmt::format(
        "--seed '{}': expected an unsigned 64-bit integer (0..18446744073709551615, or 0x hex)",
        text));
  }
  return seed;
}

// The fault subcommand's options, as given.
struct FaultOptions {
  std::string action;
  std::uint32_t id = 0, mask = 0x7FF;
  double start_ms = 0, end_ms = -1, value = 0;
  int byte = 0;
  std::uint32_t count = 0;
  std::string data_hex, probability_text, seed_text;
  CLI::Option* probability = nullptr;
  CLI::Option* seed = nullptr;
};

CLI::App* add_fault_command(CLI::App& app, FaultOptions& o) {
  auto* fault = app.add_subcommand("fault", "inject a fault");
  fault->add_option("ACTION", o.action, "drop, delay, corrupt, error-frame, bus-off, babble")
      ->required()
      ->check(CLI::IsMember({"drop", "delay", "corrupt", "error-frame", "bus-off", "babble"}));
  fault->add_option("--id", o.id, "identifier to match (or the babbling node's identifier)");
  fault->add_option("--mask", o.mask, "identifier mask (0 matches every frame)")
      ->capture_default_str();
  fault->add_option("--start-ms", o.start_ms, "bus time the fault begins, ms");
  fault->add_option("--end-ms", o.end_ms, "bus time the fault ends, ms (default: never)");
  fault->add_option("--value", o.value, "delay in ms, or the XOR mask for corrupt");
  fault->add_option("--byte", o.byte, "data byte to corrupt (0..7)");
  fault->add_option("--count", o.count, "affect at most this many frames (0: all)");
  fault->add_option("--data", o.data_hex, "babble: data bytes in hex, e.g. AABB");
  o.probability = fault->add_option(
      "--probability", o.probability_text,
      "drop, delay, corrupt: fraction of the matching frames affected, 0..1 (default 1)");
  o.probability->type_name("FRACTION");
  o.seed =
      fault->add_option("--seed", o.seed_text,
                        "seed of the rule's random stream (default 0): same seed, same frames");
  o.seed->type_name("UINT64");
  return fault;
}

// The babbling node's frame: --id with --data.
zenith::can::CanFrame babble_frame(const FaultOptions& o) {
  if (o.data_hex.size() % 2 != 0 || o.data_hex.size() > 16) {
    throw std::invalid_argument("--data: expected up to 8 bytes as hex digits");
  }
  zenith::can::CanFrame frame{};
  frame.id = o.id;
  frame.len = static_cast<std::uint8_t>(o.data_hex.size() / 2);
  for (std::size_t i = 0; i < o.data_hex.size() / 2; ++i) {
    frame.data[i] = static_cast<std::uint8_t>(std::stoul(o.data_hex.substr(2 * i, 2), nullptr, 16));
  }
  if (!zenith::can::is_valid(frame)) {
    throw std::invalid_argument("--id: not a valid 11-bit identifier");
  }
  return frame;
}

// The rule the fault options describe; throws std::invalid_argument for a bad option.
zenith::can::sim::FaultRule fault_rule(const FaultOptions& o) {
  using zenith::can::sim::FaultAction;
  zenith::can::sim::FaultRule r{};
  r.filter_id = o.id;
  r.filter_mask = o.mask;
  r.start_ns = ms_to_ns(o.start_ms);
  r.end_ns = o.end_ms < 0 ? INT64_MAX : ms_to_ns(o.end_ms);
  r.max_count = o.count;
  const bool on_frames = o.action == "drop" || o.action == "delay" || o.action == "corrupt";
  if (o.probability->count() > 0) {
    if (!on_frames) {
      throw std::invalid_argument(
          fmt::format("--probability: applies to drop, delay and corrupt, not to {}", o.action));
    }
    r.probability_ppm = parse_probability_ppm(o.probability_text);
  }
  if (o.seed->count() > 0) {
    if (!on_frames) {
      throw std::invalid_argument(
          fmt::format("--seed: applies to drop, delay and corrupt, not to {}", o.action));
    }
    r.seed = parse_seed(o.seed_text);
  }
  if (o.byte < 0 || o.byte > 7) throw std::invalid_argument("--byte: expected 0..7");
  r.byte_index = static_cast<std::uint8_t>(o.byte);
  if (o.action == "drop") r.action = FaultAction::kDrop;
  if (o.action == "delay") {
    r.action = FaultAction::kDelay;
    r.value = ms_to_ns(o.value);
  }
  if (o.action == "corrupt") {
    r.action = FaultAction::kCorrupt;
    r.value = static_cast<std::int64_t>(o.value);
  }
  if (o.action == "error-frame") r.action = FaultAction::kErrorFrame;
  if (o.action == "bus-off") r.action = FaultAction::kBusOff;
  if (o.action == "babble") {
    r.action = FaultAction::kBabble;
    r.frame = babble_frame(o);
  }
  return r;
}

void print_statistics_json(const zenith::can::sim::SimBusStatistics& s) {
  nlohmann::json ids = nlohmann::json::array(), clients = nlohmann::json::array();
  for (const auto& i : s.ids) {
    ids.push_back({{"id", i.id}, {"frames", i.frames}, {"bits", i.bits}, {"dropped", i.dropped}});
  }
  for (const auto& c : s.clients) {
    clients.push_back({{"name", c.name},
                       {"sent", c.sent},
                       {"received", c.received},
                       {"dropped", c.dropped},
                       {"overruns", c.overruns}});
  }
  std::puts(nlohmann::json{{"now_ns", s.now_ns},
                           {"load", s.load()},
                           {"busy_ns", s.busy_ns},
                           {"elapsed_ns", s.elapsed_ns},
                           {"dropped", s.dropped},
                           {"ids", ids},
                           {"clients", clients}}
                .dump()
                .c_str());
}

void print_statistics_text(const zenith::can::sim::SimBusStatistics& s) {
  fmt::print("bus time {:.6f} s, load {:.1f}%, {} frames lost\n",
             static_cast<double>(s.now_ns) / 1e9, 100 * s.load(), s.dropped);
  for (const auto& i : s.ids)
    fmt::print("  id {:03X}: {} frames, {} bits, {} lost\n", i.id, i.frames, i.bits, i.dropped);
  for (const auto& c : s.clients) {
    fmt::print("  client {}: sent {}, received {}, refused {}, overruns {}\n", c.name, c.sent,
               c.received, c.dropped, c.overruns);
  }
}
}  // namespace

int main(int argc, char** argv) {
  using namespace zenith::can;
  using namespace zenith::can::sim;
  CLI::App app{"zenith-canbus-ctl: control a running zenith-canbus"};
  app.require_subcommand(1);
  std::string socket;
  app.add_option("--socket", socket, "the bus's socket path")->required();

  int expected = 0;
  auto* start = app.add_subcommand("start", "start virtual time once N participants have joined");
  start->add_option("N", expected, "participants to wait for")->required();

  bool as_json = false;
  auto* stats = app.add_subcommand("stats", "statistics");
  stats->add_flag("--json", as_json, "one JSON object");

  FaultOptions fault_options;
  auto* fault = add_fault_command(app, fault_options);
  auto* clear = app.add_subcommand("clear-faults", "remove every fault rule");
  auto* shutdown = app.add_subcommand("shutdown", "end the daemon");
  if (const auto exit = zenith::cli::parse_command_line(app, argc, argv, "zenith-canbus-ctl")) {
    return *exit;
  }
  try {
    // The rule first: a bad option is reported before (and without) connecting.
    const FaultRule r = *fault ? fault_rule(fault_options) : FaultRule{};
    SimBusControl control(socket);
    if (*start) control.start(expected);
    if (*clear) control.clear_faults();
    if (*shutdown) control.shutdown();
    if (*fault) control.add_fault(r);
    if (*stats) {
      const SimBusStatistics s = control.statistics();
      if (as_json) {
        print_statistics_json(s);
      } else {
        print_statistics_text(s);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "zenith-canbus-ctl: %s\n", e.what());
    return 2;
  }
  return 0;
}
