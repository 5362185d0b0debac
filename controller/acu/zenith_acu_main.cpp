// zenith-acu: the antenna control unit. CANopen master of three encoders and three drives,
// 10 ms loop, joint-space or workspace closed loop; commands and telemetry over DDS.
//
//   zenith-acu --bus URI [--config FILE] [--dds-domain N | --no-dds] [--wait-for-readers N]
//              [--rt-priority P] [--cpus LIST] [--no-lock-memory] [--mode joint|workspace]
//              [--duration-s S] [--tx-window N] [--no-tx-abort] [--check-config] [--quiet]
//
// Exit status: 0 after a stop request (drives disabled), the end of --duration-s or the bus
// closing; 1 when the bus failed or the drives could not be shut down in time; 2 for bad
// arguments or configuration (the message names the file, line and field).
//
// Built with ZENITH_MUTANTS (zenith-acu-mutant, test-only) it also takes --mutant NAME|list|none
// (docs/acu.md, "Mutant build").
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "can_frames/bus/bus.hpp"
#include "can_frames/sim/sim_bus.hpp"
#include "controller/acu/acu_core.hpp"
#include "controller/acu/acu_dds.hpp"
#include "controller/acu/acu_loop.hpp"
#include "controller/acu/fault_log.hpp"
#include "controller/config/acu_config.hpp"
#include "controller/mutation/mutant.hpp"
#include "controller/realtime/realtime_setup.hpp"
#include "tools/cli/parse_command_line.hpp"
#include "tools/dds/participant.hpp"
#include "tools/process/heap_retention.hpp"
#include "tools/process/stop_signal.hpp"

namespace {

using namespace zenith;

bool stop_requested() noexcept { return process::stop_requested(); }

// Virtual time: frames that need the loop awake at once. The drives answer SYNC in identifier
// order, so the highest drive's TPDO2 closes the input window; SDO answers, heartbeats (boot-up)
// and EMCY drive the start-up and the supervision. Encoder samples and the other TPDOs queue and
// are read with their timestamps at the next wake-up: about one wake-up per cycle instead of ten.
std::vector<can::CanFilter> wake_filters(const can::NodeMap& nodes) {
  std::uint32_t last_drive = 0;
  for (const auto n : nodes.drive_nodes) last_drive = std::max<std::uint32_t>(last_drive, n);
  std::vector<can::CanFilter> f = {{0x280u + last_drive, 0x7FF}};
  for (const auto& ids : {nodes.drive_nodes, nodes.encoder_nodes}) {
    for (const auto n : ids) {
      f.push_back({0x580u + n, 0x7FF});
      f.push_back({0x700u + n, 0x7FF});
      f.push_back({0x080u + n, 0x7FF});
    }
  }
  return f;
}

// The loop's own frames as they come back (NMT, SYNC, the drives' RPDO1, SDO requests): in
// virtual time they wake the loop only while frames wait for an echo to go out.
std::vector<can::CanFilter> own_frame_filters(const can::NodeMap& nodes) {
  std::vector<can::CanFilter> f = {{0x000, 0x7FF}, {0x080, 0x7FF}};
  for (const auto n : nodes.drive_nodes) f.push_back({0x200u + n, 0x7FF});
  f.push_back({0x600, 0x780});  // SDO requests to any node
  return f;
}

struct EchoWake {
  can::sim::SimBus* bus = nullptr;
  std::vector<can::CanFilter> quiet, with_echoes;
};

// A heartbeat saying operational only refreshes the consumer's time, which it takes from the
// frame's timestamp (CanopenMaster::on_heartbeat): read at the next wake-up, it gives the same
// frames, and saves two hand-overs each time a node's 100 ms heartbeat falls between cycles.
// Any other state, or a boot-up, still wakes the loop. Not while frames wait for an echo: any
// frame of another node can then move them (BusTransmitter::on_other_frame).
constexpr std::array<can::sim::QuietFrame, 1> kQuietHeartbeats = {
    can::sim::QuietFrame{0x700, 0x780, 1, static_cast<std::uint8_t>(can::NmtState::kOperational)}};

void set_echo_wake(void* context, bool on) noexcept {
  auto& w = *static_cast<EchoWake*>(context);
  if (on) {
    (void)w.bus->set_wake_filters(w.with_echoes);
  } else {
    (void)w.bus->set_wake_filters(w.quiet, kQuietHeartbeats);
  }
}

void print_setup(const ctl::AcuConfig& c, const std::string& uri, std::optional<int> domain) {
  const auto& n = c.canopen.can.nodes;
  std::fprintf(stderr,
               "zenith-acu: bus %s, config %s, mode %s, drives %u/%u/%u, encoders "
               "0x%02X/0x%02X/0x%02X, cycle %.1f ms, DDS %s\n",
               uri.c_str(), c.source.c_str(), to_string(c.loop.initial_mode).data(),
               n.drive_nodes[0], n.drive_nodes[1], n.drive_nodes[2], n.encoder_nodes[0],
               n.encoder_nodes[1], n.encoder_nodes[2], static_cast<double>(c.loop.cycle_ns) * 1e-6,
               domain ? fmt::format("domain {}", *domain).c_str() : "off");
  if (c.calibration_path.empty()) {
    std::fprintf(stderr, "zenith-acu: estimator: the patent's closed form (no calibration)\n");
  } else {
    std::fprintf(stderr, "zenith-acu: estimator: calibrated pose, %s: %s\n",
                 c.calibration_path.c_str(), c.calibration_summary.c_str());
  }
}

double us(std::int64_t ns) { return static_cast<double>(ns) * 1e-3; }

#if ZENITH_MUTANTS
std::string mutant_list() {
  std::string text = fmt::format("{:24} {}\n", "none", "no defect (as zenith-acu)");
  for (const auto& m : ctl::mutant_catalogue()) text += fmt::format("{:24} {}\n", m.name, m.defect);
  return text;
}

/// --mutant list, answered before the other options are checked (it needs no --bus).
bool asks_for_mutant_list(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--mutant=list" ||
        (a == "--mutant" && i + 1 < argc && std::string_view(argv[i + 1]) == "list")) {
      return true;
    }
  }
  return false;
}
#endif

void print_summary(const ctl::AcuLoop& loop, const ctl::AcuCore& core, ctl::LoopEnd end,
                   const ctl::AcuDds* dds) {
  const auto t = loop.timing().summary();
  std::fprintf(stderr,
               "zenith-acu: %s after %llu cycles (%llu overruns, %llu skipped), state %s; "
               "compute p50 %.1f us p99 %.1f us max %.1f us; wake latency p99 %.1f us max %.1f "
               "us; %llu input timeouts; %llu telemetry samples dropped; %llu late SYNCs; %llu "
               "frames of another node on the drives' RPDOs\n",
               to_string(end), static_cast<unsigned long long>(loop.counters().cycle),
               static_cast<unsigned long long>(t.overruns),
               static_cast<unsigned long long>(t.skipped), to_string(core.phase()).data(),
               us(t.compute.p50_ns), us(t.compute.p99_ns), us(t.compute.max_ns),
               us(t.wake_latency.p99_ns), us(t.wake_latency.max_ns),
               static_cast<unsigned long long>(core.counters().input_timeouts),
               static_cast<unsigned long long>(loop.counters().telemetry_dropped),
               static_cast<unsigned long long>(loop.counters().sync_late),
               static_cast<unsigned long long>(core.master().foreign_rpdos().frames));
  if (dds != nullptr) {
    const auto s = dds->stats();
    std::fprintf(stderr,
                 "zenith-acu: DDS: %llu telemetry written, %llu samples of any stream abandoned "
                 "at the end, %llu commands (%llu rejected)\n",
                 static_cast<unsigned long long>(s.telemetry.written),
                 static_cast<unsigned long long>(s.telemetry.abandoned + s.status.abandoned +
                                                 s.acks.abandoned),
                 static_cast<unsigned long long>(s.commands_received),
                 static_cast<unsigned long long>(s.commands_rejected));
  }
}

struct AcuOptions {
  std::string uri, config_path, calibration_path, mode;
  int dds_domain = 0, wait_readers = 0;
  bool no_dds = false, check_only = false, quiet = false, no_lock = false, no_tx_abort = false;
  std::optional<int> rt_priority;
  std::optional<std::vector<int>> cpus;
  double duration_s = 0.0;
  std::size_t dds_batch = 1;
  std::size_t tx_window = 1;
#if ZENITH_MUTANTS
  std::string mutant_name = "none";
#endif
};

void add_options(CLI::App& app, AcuOptions& o) {
  app.add_option("--bus", o.uri, "socketcan:IFACE or sim:PATH (the built-in bus)")->required();
  app.add_option("--config", o.config_path, "ACU configuration (YAML, docs/acu-config.md)");
  app.add_option("--calibration", o.calibration_path,
                 "calibration.yaml (docs/calibration.md); overrides the configuration's");
  app.add_option("--dds-domain", o.dds_domain, "DDS domain of commands and telemetry (0..232)")
      ->check(CLI::Range(0, 232));
  app.add_flag("--no-dds", o.no_dds, "no commands, no telemetry (holds where it starts)");
  app.add_option("--dds-batch", o.dds_batch,
                 "telemetry samples handed to DDS together (default 1: each at once; the bench "
                 "uses 10 in virtual time, where a wake-up per sample costs more than the cycle)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--tx-window", o.tx_window,
                 "frames the ACU leaves unconfirmed by their echo on a bus that cannot withdraw "
                 "them (SocketCAN; default 1: a SYNC waits behind at most one frame); 0: every "
                 "frame to the bus at once, in the order sent, a FIFO")
      ->check(CLI::Range(0, static_cast<int>(ctl::BusTransmitter::kMaxWindow)));
  app.add_flag("--no-tx-abort", o.no_tx_abort,
               "never withdraw a frame from the bus for a SYNC, even where the bus can (the "
               "built-in bus): what SocketCAN does");
  app.add_option("--wait-for-readers", o.wait_readers,
                 "before starting, wait up to 20 s for this many telemetry readers")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--rt-priority", o.rt_priority, "SCHED_FIFO priority of the loop (1..99, 0: off)")
      ->check(CLI::Range(0, 99));
  app.add_option("--cpus", o.cpus, "CPU affinity of the loop, e.g. --cpus 1")->delimiter(',');
  app.add_flag("--no-lock-memory", o.no_lock, "do not mlockall and prefault");
  app.add_option("--mode", o.mode, "initial control mode")
      ->check(CLI::IsMember({"joint", "workspace"}));
  app.add_option("--duration-s", o.duration_s, "shut down after this long on the bus clock")
      ->check(CLI::PositiveNumber);
  app.add_flag("--check-config", o.check_only, "validate the configuration, print it and exit");
  app.add_flag("--quiet", o.quiet, "no start and end summaries on stderr");
#if ZENITH_MUTANTS
  app.add_option("--mutant", o.mutant_name, "test-only defect to inject (list: the names)")
      ->check(CLI::Validator(
          [](std::string& name) -> std::string {
            return ctl::find_mutant(name)
                       ? std::string()
                       : "unknown mutant '" + name + "'; known:\n" + mutant_list();
          },
          "NAME"));
#endif
}

// The configuration file (or the default) with the command line's overrides, validated; throws
// with the file, line and field of a problem.
ctl::AcuConfig load_config(const AcuOptions& o) {
  ctl::AcuConfig config =
      o.config_path.empty() ? ctl::default_acu_config() : ctl::load_acu_config(o.config_path);
  if (!o.calibration_path.empty()) ctl::apply_calibration(config, o.calibration_path);
  if (o.rt_priority) config.loop.rt_priority = *o.rt_priority;
  if (o.cpus) config.loop.cpus = *o.cpus;
  if (o.no_lock) config.loop.lock_memory = false;
  if (!o.mode.empty()) {
    config.loop.initial_mode =
        o.mode == "joint" ? ctl::ControlMode::kJoint : ctl::ControlMode::kWorkspace;
  }
  if (const std::string problem = ctl::validate(config); !problem.empty()) {
    throw std::invalid_argument(config.source + ": " + problem);
  }
  return config;
}

// On the built-in bus: wake on the input window's frames, and on the loop's own echoes while
// they are awaited.
void set_up_echo_wake(can::Bus& bus, const can::NodeMap& nodes, EchoWake& echo_wake) {
  auto* sim = dynamic_cast<can::sim::SimBus*>(&bus);
  if (sim == nullptr) return;
  echo_wake.bus = sim;
  echo_wake.quiet = wake_filters(nodes);
  echo_wake.with_echoes = echo_wake.quiet;
  for (const auto& f : own_frame_filters(nodes)) echo_wake.with_echoes.push_back(f);
  sim->set_wake_filters(echo_wake.quiet, kQuietHeartbeats);
}

// The loop thread's real-time policy, from the calling thread (which becomes the loop thread).
void apply_loop_realtime(const ctl::AcuConfig& config, bool quiet) {
  ctl::RealtimeRequest rt;
  rt.rt_priority = config.loop.rt_priority;
  rt.cpus = config.loop.cpus;
  rt.lock_memory = config.loop.lock_memory;
  // Mutant normal-priority: the loop thread keeps SCHED_OTHER. Mutant page-per-cycle: memory
  // not locked (so that the loop's fresh page each cycle can fault; acu_loop.cpp).
  if (ctl::mutant_active(ctl::Mutant::kNormalPriority)) rt.rt_priority = 0;
  if (ctl::mutant_active(ctl::Mutant::kPagePerCycle)) rt.lock_memory = false;
  const ctl::RealtimeReport report = ctl::apply_realtime(rt);
  for (const auto& w : report.warnings)
    std::fprintf(stderr, "zenith-acu: warning: %s\n", w.c_str());
  if (!quiet) std::fprintf(stderr, "zenith-acu: loop thread: %s\n", report.summary().c_str());
}

int exit_status(ctl::LoopEnd end) {
  switch (end) {
    case ctl::LoopEnd::kShutDown:
    case ctl::LoopEnd::kEndTime:
    case ctl::LoopEnd::kBusClosed:
      return 0;
    default:
      return 1;
  }
}

// Opens the bus and DDS and runs the loop until it ends; the exit status.
int run(const ctl::AcuConfig& config, const AcuOptions& o, std::optional<int> domain) {
  try {
    process::install_stop_handlers();
    ctl::AcuCore core(config);
    can::BusOptions options;
    options.client_name = "acu";
    options.receive_own_frames = true;  // the SYNC's echo stamps the telemetry with its bus time
    std::unique_ptr<can::Bus> bus = can::open_bus(o.uri, options);
    // Before any thread (DDS's, the fault log's).
    process::reserve_heap(process::heap_reserve_bytes(can::sim::in_virtual_time(*bus)));
    EchoWake echo_wake;
    set_up_echo_wake(*bus, config.canopen.can.nodes, echo_wake);
    // Faults to stderr as they latch, from a thread of their own (the loop only queues them).
    ctl::FaultEventRing fault_events;
    ctl::FaultLog fault_log(fault_events, stderr);

    ctl::AcuCommandRing commands;
    ctl::LoopSnapshot snapshot;
    std::unique_ptr<ctl::AcuDds> dds;
    if (domain) {
      // Batches cross in one DDS message each (the writers flush after each batch).
      if (o.dds_batch > 1) dds::set_write_batching(true);
      dds = std::make_unique<ctl::AcuDds>(*domain, core.config().control, commands, snapshot,
                                          config.loop.telemetry_ring_samples, o.dds_batch);
      if (o.wait_readers > 0 &&
          !dds->wait_for_readers(o.wait_readers, std::chrono::seconds(20), &stop_requested)) {
        if (stop_requested()) {  // before the drives were touched: nothing to disable
          if (!o.quiet) std::fprintf(stderr, "zenith-acu: stopped before its readers appeared\n");
          return 0;
        }
        std::fprintf(stderr, "zenith-acu: %d telemetry reader(s) did not appear within 20 s\n",
                     o.wait_readers);
        return 1;
      }
    }

    // After the DDS threads exist, so that only the loop thread gets the real-time policy.
    apply_loop_realtime(config, o.quiet);

    ctl::AcuLoop loop(core, *bus, dds.get(), domain ? &commands : nullptr, &snapshot,
                      &stop_requested, &fault_events);
    loop.set_own_frame_echo(options.receive_own_frames, o.tx_window, !o.no_tx_abort);
    if (echo_wake.bus != nullptr && echo_wake.bus->virtual_time()) {
      loop.set_echo_wake(&set_echo_wake, &echo_wake);
    }
    if (can::sim::in_virtual_time(*bus)) {
      loop.set_compute_clock(ctl::AcuLoop::ComputeClock::kThreadCpu);
    }
    const ctl::LoopEnd end = loop.run(
        o.duration_s > 0 ? static_cast<std::int64_t>(o.duration_s * 1e9) : ctl::AcuLoop::kNever);
    // Off the bus before the DDS goodbyes (the loop has handed over its last frames, and is not
    // run again): in virtual time a participant that is not blocked holds everybody's clock.
    echo_wake.bus = nullptr;
    bus.reset();
    // What cannot be delivered within 2 s is abandoned (counted in the summary): a reader
    // that died without a goodbye (a killed bench) acknowledges nothing until its lease ends.
    if (dds && !dds->finish(std::chrono::seconds(2)) && !o.quiet) {
      std::fprintf(stderr, "zenith-acu: not every DDS sample was acknowledged\n");
    }
    fault_log.stop();  // its last lines before the summary
    if (!o.quiet) print_summary(loop, core, end, dds.get());
    return exit_status(end);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "zenith-acu: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "zenith-acu: %s\n", e.what());
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  zenith::process::retain_freed_heap();  // no page faults from a trimmed heap (its header)
#if ZENITH_MUTANTS
  if (asks_for_mutant_list(argc, argv)) {
    std::fputs(mutant_list().c_str(), stdout);
    return 0;
  }
#endif
  CLI::App app{"zenith-acu: the antenna control unit (CANopen master, 10 ms workspace loop)"};
  AcuOptions o;
  add_options(app, o);
  if (const auto exit = zenith::cli::parse_command_line(app, argc, argv, "zenith-acu")) {
    return *exit;
  }

#if ZENITH_MUTANTS
  // Before the configuration: a mutant may act on how it is applied (calibration-sign).
  ctl::set_active_mutant(*ctl::find_mutant(o.mutant_name));
#endif
  ctl::AcuConfig config;
  try {
    config = load_config(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "zenith-acu: %s\n", e.what());
    return 2;
  }
  const std::optional<int> domain = o.no_dds ? std::nullopt : std::optional<int>(o.dds_domain);
  if (!o.quiet || o.check_only) print_setup(config, o.uri, domain);
#if ZENITH_MUTANTS
  if (!o.quiet || o.check_only) {
    std::fprintf(stderr, "zenith-acu: mutant %s\n", o.mutant_name.c_str());
  }
#endif
  if (o.check_only) return 0;
  return run(config, o, domain);
}
