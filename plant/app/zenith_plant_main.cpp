// zenith-plant: the plant emulator. Three CiA 406 encoders and three CiA 402 drives on the bus,
// moving an emulated mechanism with realistic errors; ground truth over DDS.
//
//   zenith-plant --bus URI [--config FILE] [--seed N] [--dds-domain N | --no-dds]
//                [--duration-s S] [--check-config] [--quiet] [--lock-memory]
//
// Exit status: 0 after a stop request, the bus closing or --duration-s; 1 when the bus failed;
// 2 for bad arguments or configuration (the message names the file, line and field).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <optional>
#include <vector>

#include "can_frames/bus/bus.hpp"
#include "can_frames/sim/sim_bus.hpp"
#include "plant/app/plant_runner.hpp"
#include "plant/core/plant_setup.hpp"
#include "plant/physics/ideal_mount.hpp"
#include "plant/physics/mount_summary.hpp"
#include "plant/physics/site_draw.hpp"
#include "plant/truth/truth_publisher.hpp"
#include "tools/cli/parse_command_line.hpp"
#include "tools/dds/participant.hpp"
#include "tools/process/heap_retention.hpp"
#include "tools/process/memory_lock.hpp"
#include "tools/process/stop_signal.hpp"

namespace {

using namespace zenith;

// The frames the plant acts on: NMT, SYNC, the drives' RPDO1 and SDO requests to its nodes.
// Only NMT, SYNC and SDO need to wake it; RPDOs take effect at the next SYNC.
std::vector<can::CanFilter> receive_filters(const can::NodeMap& nodes) {
  std::vector<can::CanFilter> f = {{0x000, 0x7FF}, {0x080, 0x7FF}};
  for (const auto n : nodes.drive_nodes) f.push_back({0x200u + n, 0x7FF});
  for (const auto n : nodes.drive_nodes) f.push_back({0x600u + n, 0x7FF});
  for (const auto n : nodes.encoder_nodes) f.push_back({0x600u + n, 0x7FF});
  return f;
}

std::vector<can::CanFilter> wake_filters(const can::NodeMap& nodes) {
  std::vector<can::CanFilter> f = {{0x000, 0x7FF}, {0x080, 0x7FF}};
  for (const auto n : nodes.drive_nodes) f.push_back({0x600u + n, 0x7FF});
  for (const auto n : nodes.encoder_nodes) f.push_back({0x600u + n, 0x7FF});
  return f;
}

void print_setup(const plant::PlantSetup& s, const std::string& uri, std::optional<int> domain) {
  std::fprintf(
      stderr,
      "zenith-plant: bus %s, config %s, profile %s%s, seed %llu, drives %u/%u/%u, "
      "encoders 0x%02X/0x%02X/0x%02X, %zu fault(s), truth %s\n",
      uri.c_str(), s.source.c_str(), s.params.profile.c_str(),
      s.params.ideal_mount ? " (ideal mount)" : "",
      static_cast<unsigned long long>(s.params.physics.seed), s.nodes.drive_nodes[0],
      s.nodes.drive_nodes[1], s.nodes.drive_nodes[2], s.nodes.encoder_nodes[0],
      s.nodes.encoder_nodes[1], s.nodes.encoder_nodes[2], s.faults.size(),
      domain ? fmt::format("on DDS domain {} at {} Hz", *domain, s.truth_rate_hz).c_str() : "off");
  // How the mount is built and where it truly stands (the draws are the model's: same params,
  // same numbers).
  const plant::PlantParams built = plant::apply_ideal_mount(s.params);
  std::fprintf(stderr, "zenith-plant: %s\n",
               plant::describe_mount(built, plant::draw_assembly(built)).c_str());
  std::fprintf(stderr, "zenith-plant: %s\n",
               plant::describe_site(built.site, plant::draw_site(built)).c_str());
}

struct PlantOptions {
  std::string uri, config_path;
  std::optional<std::uint64_t> seed;
  int dds_domain = 0;
  bool no_dds = false, check_only = false, quiet = false, lock_memory = false;
  double duration_s = 0.0;
  int wait_readers = 0;
  std::size_t dds_batch = 1;
};

void add_options(CLI::App& app, PlantOptions& o) {
  app.add_option("--bus", o.uri, "socketcan:IFACE or sim:PATH (the built-in bus)")->required();
  app.add_option("--config", o.config_path, "plant configuration (YAML); default: typical profile");
  app.add_option("--seed", o.seed, "seed of every random draw (overrides physics.seed)");
  app.add_option("--dds-domain", o.dds_domain, "DDS domain of the ground truth (0..232)")
      ->check(CLI::Range(0, 232));
  app.add_flag("--no-dds", o.no_dds, "publish no ground truth");
  app.add_option("--dds-batch", o.dds_batch,
                 "truth samples handed to DDS together (default 1: each at once; the bench "
                 "uses 10 in virtual time, where a wake-up per sample costs more than the cycle)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--duration-s", o.duration_s, "stop after this long on the bus clock")
      ->check(CLI::PositiveNumber);
  app.add_option("--wait-for-truth-readers", o.wait_readers,
                 "before powering on, wait up to 20 s for this many truth readers")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--check-config", o.check_only, "validate the configuration, print it and exit");
  app.add_flag("--quiet", o.quiet, "no start and end summaries on stderr");
  app.add_flag("--lock-memory", o.lock_memory,
               "mlockall: no page faults under memory pressure (a refusal is a warning)");
}

void print_end(plant::RunEnd end, double elapsed_s, const plant::PlantRunStats& st,
               std::uint64_t abandoned, bool flushed) {
  std::fprintf(stderr,
               "zenith-plant: %s after %.3f s: %llu frames in, %llu out, %llu send failures, "
               "%llu physics steps, %llu wake-ups, %llu truth samples (%llu dropped, %llu "
               "abandoned at the end%s)\n",
               plant::to_string(end), elapsed_s,
               static_cast<unsigned long long>(st.frames_received),
               static_cast<unsigned long long>(st.frames_sent),
               static_cast<unsigned long long>(st.send_failures),
               static_cast<unsigned long long>(st.core.physics_steps),
               static_cast<unsigned long long>(st.wakeups),
               static_cast<unsigned long long>(st.core.truth_samples),
               static_cast<unsigned long long>(st.core.truth_dropped),
               static_cast<unsigned long long>(abandoned), flushed ? "" : ", not all acknowledged");
}

// Opens the bus and the truth publisher and runs the plant until it ends; the exit status.
int run(const plant::PlantSetup& setup, const PlantOptions& o, std::optional<int> domain) {
  try {
    process::install_stop_handlers();
    can::BusOptions options;
    options.client_name = "plant";
    options.filters = receive_filters(setup.nodes);
    const std::unique_ptr<can::Bus> bus = can::open_bus(o.uri, options);
    // Before any thread (DDS's, the fault log's).
    process::reserve_heap(process::heap_reserve_bytes(can::sim::in_virtual_time(*bus)));
    std::unique_ptr<can::sim::SimBusControl> control;
    if (auto* sim = dynamic_cast<can::sim::SimBus*>(bus.get())) {
      const auto wake = wake_filters(setup.nodes);
      sim->set_wake_filters(wake);
      control = std::make_unique<can::sim::SimBusControl>(o.uri.substr(4));
    }
    std::unique_ptr<plant::TruthPublisher> truth;
    // Batches cross in one DDS message each (the writers flush after each batch).
    if (o.dds_batch > 1) dds::set_write_batching(true);
    if (domain) truth = std::make_unique<plant::TruthPublisher>(*domain, 8192, o.dds_batch);
    if (truth && o.wait_readers > 0 &&
        !truth->wait_for_readers(o.wait_readers, std::chrono::seconds(20),
                                 &process::stop_requested)) {
      if (process::stop_requested()) {
        if (!o.quiet) std::fprintf(stderr, "zenith-plant: stopped before its readers appeared\n");
        return 0;
      }
      std::fprintf(stderr, "zenith-plant: %d truth reader(s) did not appear within 20 s\n",
                   o.wait_readers);
      return 1;
    }
    plant::PlantRunner runner(setup, *bus, truth.get(), control.get());
    const plant::RunEnd end = runner.run(
        o.duration_s > 0 ? static_cast<std::int64_t>(o.duration_s * 1e9) : plant::kNever);
    // What cannot be delivered within 2 s is abandoned and counted: a reader that died without
    // a goodbye (a killed bench) acknowledges nothing until its lease ends.
    bool flushed = true;
    std::uint64_t abandoned = 0;
    if (truth) {
      flushed = truth->finish(std::chrono::seconds(2));
      const auto s = truth->stats();
      abandoned = s.truth.abandoned + s.events.abandoned;
    }
    if (!o.quiet) {
      print_end(end, static_cast<double>(bus->clock().now_ns() - runner.start_ns()) * 1e-9,
                runner.stats(), abandoned, flushed);
    }
    return end == plant::RunEnd::kBusError ? 1 : 0;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "zenith-plant: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "zenith-plant: %s\n", e.what());
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  zenith::process::retain_freed_heap();  // no page faults from a trimmed heap (its header)
  CLI::App app{"zenith-plant: CANopen encoders and drives over an emulated 3RSR mount"};
  PlantOptions o;
  add_options(app, o);
  if (const auto exit = zenith::cli::parse_command_line(app, argc, argv, "zenith-plant")) {
    return *exit;
  }

  plant::PlantSetup setup;
  try {
    setup = o.config_path.empty() ? plant::default_plant_setup()
                                  : plant::load_plant_setup(o.config_path);
    if (o.seed) setup.params.physics.seed = *o.seed;
    plant::validate(setup.params);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "zenith-plant: %s\n", e.what());
    return 2;
  }
  const std::optional<int> domain = o.no_dds ? std::nullopt : std::optional<int>(o.dds_domain);
  if (!o.quiet || o.check_only) print_setup(setup, o.uri, domain);
  if (o.check_only) return 0;

  if (o.lock_memory) (void)process::lock_process_memory_or_warn("zenith-plant", o.quiet);
  return run(setup, o, domain);
}
