// zenith-canbus-bench [--frames N] [--sim-seconds S] [--canbus PATH] [--daemon-arg ARG ...]
//                     [--only floor|latency|throughput|virtual]
// Figures of the built-in bus for docs/PERFORMANCE.md:
//  0. the machine's floor: a process round trip over a Unix socket, and what a thread that
//     only spins loses per frame-time window;
//  1. real-time send-to-receive latency (median, p99) of a 1-, a 4- and an 8-byte frame, paced,
//     with and without the frame's own time on the wire;
//  2. real-time throughput, back to back;
//  3. virtual-time speed for the bench's schedule, as simulated seconds per wall second: every
//     10 ms the controller wakes once and sends SYNC and 3 drive targets, the plant answers
//     the SYNC with 6 drive status frames, and its 3 encoders send on their own 10 ms timer.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>
#include <vector>

#include "can_frames/bus/real_time_clock.hpp"
#include "can_frames/sim/daemon_process.hpp"
#include "can_frames/sim/frame_timing.hpp"
#include "can_frames/sim/sim_bus.hpp"

namespace {

using namespace zenith::can;
using namespace zenith::can::sim;
constexpr std::int64_t kMs = 1'000'000, kUs = 1'000;

CanFrame frame(std::uint32_t id, std::uint8_t len, std::uint8_t fill) {
  CanFrame f;
  f.id = id;
  f.len = len;
  f.data.fill(fill);
  return f;
}

BusOptions named(const char* n) {
  BusOptions o;
  o.client_name = n;
  return o;
}

double percentile(std::vector<std::int64_t> v, double p) {
  std::sort(v.begin(), v.end());
  return static_cast<double>(v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))]);
}

// The machine's floor: a message to another process and back over a Unix SOCK_SEQPACKET pair,
// no daemon. Every figure below is made of such wake-ups.
void process_round_trip(int n) {
  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv) != 0) return;
  const pid_t child = ::fork();
  if (child == 0) {
    ::close(sv[0]);  // so that the parent's close ends our loop
    char buf[72];
    while (::recv(sv[1], buf, sizeof(buf), 0) > 0) ::send(sv[1], buf, sizeof(buf), 0);
    ::_exit(0);
  }
  ::close(sv[1]);
  char buf[72] = {};
  std::vector<std::int64_t> rtt;
  for (int i = 0; i < n; ++i) {
    const auto a = std::chrono::steady_clock::now();
    ::send(sv[0], buf, sizeof(buf), 0);
    ::recv(sv[0], buf, sizeof(buf), 0);
    rtt.push_back(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - a)
            .count());
  }
  ::close(sv[0]);
  ::waitpid(child, nullptr, 0);
  fmt::print(
      "machine floor: process round trip over a Unix socket: median {:.1f} us, p99 {:.1f} us\n",
      percentile(rtt, 0.5) / 1e3, percentile(rtt, 0.99) / 1e3);
}

// One frame, `n` times, paced.
void latency_of(const std::string& canbus, const std::vector<std::string>& daemon_args, int n,
                const CanFrame& f, const char* what) {
  DaemonProcess daemon(canbus, false, daemon_args);
  SimBus tx(daemon.socket_path(), named("tx")), rx(daemon.socket_path(), named("rx"));
  const std::int64_t wire_ns = bits_to_ns(frame_bits(f), 1'000'000);
  std::vector<std::int64_t> total, overhead;
  for (int i = 0; i < n; ++i) {
    const std::int64_t t0 = tx.clock().now_ns();
    tx.send(f);
    TimedFrame got;
    if (rx.receive(got, t0 + 100 * kMs) != BusStatus::kOk) continue;
    const std::int64_t dt = rx.clock().now_ns() - t0;
    total.push_back(dt);
    overhead.push_back(dt - wire_ns);
    tx.clock().sleep_until(t0 + 500 * kUs);  // paced: measure latency, not queueing
  }
  fmt::print("real-time latency, {} frames of {} bytes, {} (wire time {:.1f} us):\n", total.size(),
             f.len, what, static_cast<double>(wire_ns) / 1e3);
  fmt::print("  send to receive: median {:.1f} us, p99 {:.1f} us, max {:.1f} us\n",
             percentile(total, 0.5) / 1e3, percentile(total, 0.99) / 1e3,
             percentile(total, 1.0) / 1e3);
  fmt::print("  beyond the wire time: median {:.1f} us, p99 {:.1f} us\n",
             percentile(overhead, 0.5) / 1e3, percentile(overhead, 0.99) / 1e3);
}

// The frames of the 10 ms loop by length: SYNC with its counter, an encoder's position, a
// drive's status (at 1 Mbit/s an 8-byte frame alone is on the wire for over 100 µs).
void latency(const std::string& canbus, const std::vector<std::string>& daemon_args, int n) {
  latency_of(canbus, daemon_args, n, frame(0x080, 1, 0x01), "SYNC");
  latency_of(canbus, daemon_args, n, frame(0x185, 4, 0x5A), "encoder TPDO");
  latency_of(canbus, daemon_args, n, frame(0x281, 8, 0x33), "drive TPDO");
}

void throughput(const std::string& canbus, const std::vector<std::string>& daemon_args, int n) {
  DaemonProcess daemon(canbus, false, daemon_args);
  SimBus tx(daemon.socket_path(), named("tx")), rx(daemon.socket_path(), named("rx"));
  const CanFrame f = frame(0x281, 8, 0x33);
  int received = 0;
  std::thread reader([&] {
    TimedFrame got;
    while (received < n && rx.receive(got, rx.clock().now_ns() + 2000 * kMs) == BusStatus::kOk)
      ++received;
  });
  const auto start = std::chrono::steady_clock::now();
  int sent = 0;
  while (sent < n) {
    if (tx.send(f) == BusStatus::kOk) {
      ++sent;
    } else {
      std::this_thread::sleep_for(std::chrono::microseconds(50));
    }
  }
  reader.join();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double capacity = 1e9 / static_cast<double>(bits_to_ns(frame_bits(f), 1'000'000));
  fmt::print(
      "real-time throughput: {} of {} 8-byte frames in {:.3f} s = {:.0f} frames/s "
      "(a 1 Mbit/s bus carries at most {:.0f}/s of this frame)\n",
      received, n, s, received / s, capacity);
}

void virtual_speed(const std::string& canbus, const std::vector<std::string>& daemon_args,
                   double sim_seconds, bool wake_on_sync_only) {
  DaemonProcess daemon(canbus, true, daemon_args);
  SimBusControl control(daemon.socket_path());
  SimBus acu(daemon.socket_path(), named("acu")), plant(daemon.socket_path(), named("plant"));
  // The plant acts on SYNC only: the targets queue until it.
  const CanFilter sync_only[] = {{0x080, 0x7FF}};
  if (wake_on_sync_only) plant.set_wake_filters(sync_only);
  control.start(2);
  const std::int64_t end = static_cast<std::int64_t>(sim_seconds * 1e9);
  const auto start = std::chrono::steady_clock::now();
  std::thread t_plant([&] {
    // The plant: answers each SYNC with the 6 drive status frames (TPDO1 and TPDO2 of 3 drives)
    // and takes the targets; its 3 encoders send their positions on their own 10 ms timer,
    // out of phase with SYNC.
    constexpr std::int64_t kEncoderPhase = 3 * kMs;
    std::int64_t next_encoders = kEncoderPhase;
    TimedFrame f;
    while (plant.clock().now_ns() < end) {
      const BusStatus s = plant.receive(f, next_encoders);
      if (s == BusStatus::kOk) {
        if (f.frame.id != 0x080) continue;
        for (std::uint32_t n = 1; n <= 3; ++n) {
          plant.send(frame(0x180 + n, 6, 0x11));
          plant.send(frame(0x280 + n, 8, 0x22));
        }
      } else if (s == BusStatus::kTimeout) {
        for (std::uint32_t n = 1; n <= 3; ++n)
          plant.send(frame(0x190 + n, 4, static_cast<std::uint8_t>(n)));
        next_encoders += 10 * kMs;
      } else {
        break;
      }
    }
    plant.clock().sleep_until(end + 10 * kMs);  // keep blocking until the controller is done
  });
  // The controller: one wake-up per cycle. It sleeps until the cycle starts, reads what came
  // during the last one, and sends SYNC and its 3 targets together.
  std::int64_t frames = 0;
  for (std::int64_t t = 0; t < end; t += 10 * kMs) {
    acu.clock().sleep_until(t);
    TimedFrame f;
    while (acu.receive(f, t) == BusStatus::kOk) ++frames;  // what arrived while asleep
    acu.send(frame(0x080, 1, 1));
    for (std::uint32_t n = 1; n <= 3; ++n) acu.send(frame(0x200 + n, 6, 0x44));
  }
  acu.clock().sleep_until(end + 10 * kMs);
  t_plant.join();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const SimBusStatistics stats = control.statistics();
  std::uint64_t on_bus = 0;
  for (const auto& s : stats.ids) on_bus += s.frames;
  const double cycles = sim_seconds / 0.010;
  fmt::print(
      "virtual time ({}): {:.1f} simulated s in {:.3f} wall s = {:.0f}x real time, {:.1f} us "
      "per 10 ms cycle ({} frames on the bus, load {:.1f}%, {} frames read by the controller)\n",
      wake_on_sync_only ? "plant woken by SYNC only" : "plant woken by every frame", sim_seconds,
      wall, sim_seconds / wall, wall * 1e6 / cycles, on_bus, 100 * stats.load(), frames);
}

// The other floor: what the machine takes from a thread that never sleeps. Spins for as long
// as `n` frames of the latency run take on the wire, and sums, per window of one such frame's
// wire time, the gaps over 2 µs between two clock reads (interrupts, the hypervisor, other
// tasks). A frame's latency beyond the wire cannot be better than this at any percentile.
void spinning_thread_losses(int n, std::int64_t window_ns) {
  std::vector<std::int64_t> lost;
  lost.reserve(static_cast<std::size_t>(n));
  std::int64_t last = monotonic_now_ns(), window_end = last + window_ns, in_window = 0;
  while (lost.size() < static_cast<std::size_t>(n)) {
    const std::int64_t t = monotonic_now_ns();
    if (t - last > 2'000) in_window += t - last;
    last = t;
    if (t >= window_end) {
      lost.push_back(in_window);
      in_window = 0;
      window_end = t + window_ns;
    }
  }
  fmt::print(
      "machine floor: a spinning thread loses per {:.0f} us window: median {:.1f} us, p99 "
      "{:.1f} us, max {:.1f} us\n",
      static_cast<double>(window_ns) / 1e3, percentile(lost, 0.5) / 1e3,
      percentile(lost, 0.99) / 1e3, percentile(lost, 1.0) / 1e3);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"zenith-canbus-bench: figures of the built-in bus"};
  int frames = 20000;
  double sim_seconds = 60.0;
  std::string canbus = (std::filesystem::path(argv[0]).parent_path() / "zenith-canbus").string();
  app.add_option("--frames", frames, "frames for latency and throughput")->capture_default_str();
  app.add_option("--sim-seconds", sim_seconds, "simulated time for the virtual-time run")
      ->capture_default_str();
  app.add_option("--canbus", canbus, "the zenith-canbus binary")->capture_default_str();
  std::vector<std::string> daemon_args;
  app.add_option("--daemon-arg", daemon_args,
                 "an argument for zenith-canbus, e.g. --daemon-arg=--spin-us=20 (repeatable)");
  std::string only;
  app.add_option("--only", only, "run one part: floor, latency, throughput or virtual")
      ->check(CLI::IsMember({"floor", "latency", "throughput", "virtual"}));
  CLI11_PARSE(app, argc, argv);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  try {
    auto wanted = [&](const char* part) { return only.empty() || only == part; };
    if (wanted("floor")) {
      process_round_trip(frames);
      spinning_thread_losses(frames, bits_to_ns(frame_bits(frame(0x185, 4, 0x5A)), 1'000'000));
    }
    if (wanted("latency")) latency(canbus, daemon_args, frames);
    if (wanted("throughput")) throughput(canbus, daemon_args, frames);
    if (wanted("virtual")) {
      virtual_speed(canbus, daemon_args, sim_seconds, false);
      virtual_speed(canbus, daemon_args, sim_seconds, true);
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "zenith-canbus-bench: {}\n", e.what());
    return 2;
  }
  return 0;
}
