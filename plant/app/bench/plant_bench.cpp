// zenith-plant-bench: how much faster than real time zenith-plant runs in the built-in bus's
// virtual time. It starts a bus and a plant, boots the network and enables the drives like a
// minimal master, then runs the controller's schedule on its own: every 10 ms one wake-up that
// takes the plant's frames, sends three CSP targets (a slow sine) and SYNC.
//
//   zenith-plant-bench --canbus PATH --plant PATH [--sim-seconds S] [--truth-domain N]
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include "can_frames/frames/nmt.hpp"
#include "can_frames/frames/pdo.hpp"
#include "can_frames/frames/sync.hpp"
#include "can_frames/sim/daemon_process.hpp"
#include "can_frames/sim/sim_bus.hpp"

extern char** environ;

using namespace zenith;

int main(int argc, char** argv) {
  CLI::App app{"zenith-plant-bench: zenith-plant's speed in virtual time"};
  std::string canbus, plant_path;
  double sim_seconds = 60.0;
  std::optional<int> truth_domain;
  app.add_option("--canbus", canbus, "the zenith-canbus binary")->required();
  app.add_option("--plant", plant_path, "the zenith-plant binary")->required();
  app.add_option("--sim-seconds", sim_seconds, "simulated time to run")->check(CLI::PositiveNumber);
  app.add_option("--truth-domain", truth_domain, "publish truth on this DDS domain (no reader)");
  CLI11_PARSE(app, argc, argv);

  constexpr std::int64_t kCycle_ns = 10'000'000;
  can::sim::DaemonProcess daemon(canbus, true);
  can::sim::SimBusControl control(daemon.socket_path());
  can::BusOptions options;
  options.client_name = "bench-master";
  auto bus = std::make_unique<can::sim::SimBus>(daemon.socket_path(), options);
  std::vector<std::string> args = {plant_path, "--bus", daemon.uri(), "--quiet"};
  if (truth_domain) {
    args.insert(args.end(), {"--dds-domain", std::to_string(*truth_domain)});
  } else {
    args.push_back("--no-dds");
  }
  std::vector<char*> argv_c;
  for (auto& a : args) argv_c.push_back(a.data());
  argv_c.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv_c[0], nullptr, nullptr, argv_c.data(), environ) != 0) {
    std::fprintf(stderr, "zenith-plant-bench: cannot start %s\n", plant_path.c_str());
    return 2;
  }
  const auto spawned = std::chrono::steady_clock::now();
  control.start(2);

  std::array<std::int32_t, 3> p0{};
  std::uint64_t frames = 0;
  const auto cycles = static_cast<std::int64_t>(sim_seconds * 1e9 / kCycle_ns);
  bus->clock().sleep_until(5'000'000);
  // The clock starts once the plant is up and time runs: its start-up (exec, loading, building
  // the model) is printed apart, as the bench's own speed figure does.
  const auto wall0 = std::chrono::steady_clock::now();
  const double startup_s = std::chrono::duration<double>(wall0 - spawned).count();
  bus->send(can::encode(can::NmtFrame{can::NmtCommand::kStart, 0}));
  // No frame wakes the master: one wake-up per cycle, at its start, and the frames of the
  // cycle come out of the queue then, in order.
  const can::CanFilter none[] = {{0x7FF, 0x7FF}};
  bus->set_wake_filters(none);
  for (std::int64_t k = 1; k <= cycles; ++k) {
    const std::int64_t t = k * kCycle_ns;
    can::TimedFrame f;
    while (bus->receive(f, t) == can::BusStatus::kOk) {
      ++frames;
      can::DriveStatus st;
      if (k <= 2 && can::decode(f.frame, st).ok() && st.node >= 1 && st.node <= 3) {
        p0[st.node - 1u] = st.position_actual_pu;
      }
    }
    // Shutdown, switch on, enable, then track a slow sine.
    const std::uint16_t cw = k < 3 ? 0x06 : (k < 4 ? 0x07 : 0x0F);
    const double s = std::sin(2.0 * M_PI * 0.05 * static_cast<double>(t) * 1e-9);
    for (std::uint8_t node = 1; node <= 3; ++node) {
      const std::int32_t target =
          k < 5 ? p0[node - 1u] : p0[node - 1u] + static_cast<std::int32_t>(20000.0 * s * node);
      bus->send(can::encode(can::DriveCommand{node, cw, target}));
    }
    bus->send(can::encode(can::Sync{static_cast<std::uint8_t>(1 + (k - 1) % 240)}));
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  std::printf(
      "plant in virtual time: %.1f s simulated in %.3f s wall = %.0fx real time "
      "(%llu frames from the plant, %.1f us per 10 ms cycle; start-up before that %.3f s)\n",
      sim_seconds, wall_s, sim_seconds / wall_s, static_cast<unsigned long long>(frames),
      wall_s * 1e6 / static_cast<double>(cycles), startup_s);
  std::fflush(stdout);
  // Let the last sends go out, leave the bus, then stop the plant (SIGKILL after 5 s).
  bus->clock().sleep_until((cycles + 1) * kCycle_ns);
  bus.reset();
  kill(pid, SIGTERM);
  for (int i = 0; i < 500; ++i) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return 0;
    usleep(10'000);
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  std::fprintf(stderr, "zenith-plant-bench: the plant did not stop within 5 s; killed\n");
  return 0;
}
