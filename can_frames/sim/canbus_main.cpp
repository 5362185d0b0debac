// zenith-canbus --socket PATH [--bitrate BPS] [--virtual-time] [--verbose] [--spin-us N]
//               [--timer-lead-us N] [--listen-fd N]
// The built-in CAN bus daemon. Ends on SIGTERM/SIGINT or a control client's shutdown.
#include <CLI/CLI.hpp>

#include <sys/prctl.h>

#include <csignal>
#include <cstdio>
#include <iostream>
#include <optional>

#include "can_frames/sim/bus_daemon.hpp"
#include "tools/cli/parse_command_line.hpp"
#include "tools/process/memory_lock.hpp"

namespace {
zenith::can::sim::BusDaemon* g_daemon = nullptr;
void on_signal(int) {
  if (g_daemon) g_daemon->request_stop();
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"zenith-canbus: the built-in CAN bus (Unix socket, optional virtual time)"};
  zenith::can::sim::DaemonOptions options;
  app.add_option("--socket", options.socket_path, "socket path, in a private (0700) directory")
      ->required();
  app.add_option("--bitrate", options.bitrate_bps, "bit rate, bit/s")->capture_default_str();
  app.add_flag("--virtual-time", options.virtual_time,
               "lockstep virtual time: a discrete-event scheduler that the participants run "
               "over a shared timeline the daemon lays out");
  app.add_flag("--verbose", options.verbose, "report clients joining and leaving on stderr");
  app.add_option("--listen-fd", options.listen_fd,
                 "serve on this inherited descriptor, a socket already bound to --socket and "
                 "listening (clients may connect before the daemon is up)")
      ->check(CLI::Range(0, 1 << 20));
  bool lock_memory = false;
  app.add_flag("--lock-memory", lock_memory,
               "mlockall: no page faults under memory pressure (a refusal is a warning)");
  std::optional<std::int64_t> spin_us;
  std::int64_t lead_us = options.timer_lead_ns / 1000;
  app.add_option("--spin-us", spin_us,
                 "the clients' waits spin this long before sleeping (virtual time: the "
                 "participants'); default 50 in real time, 200 in virtual time");
  app.add_option("--timer-lead-us", lead_us,
                 "real time: the daemon and the receivers wake this early before an end of "
                 "transmission and spin to it")
      ->capture_default_str();
  if (const auto exit = zenith::cli::parse_command_line(app, argc, argv, "zenith-canbus")) {
    return *exit;
  }
  if (spin_us) options.spin_ns = *spin_us * 1000;
  options.timer_lead_ns = lead_us * 1000;
  try {
    zenith::can::sim::BusDaemon daemon(options);
    g_daemon = &daemon;
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigaction(SIGTERM, &sa, nullptr);
    sigaction(SIGINT, &sa, nullptr);
    std::signal(SIGPIPE, SIG_IGN);
    // Wake at the end of each transmission to the ns, not with the default 50 µs timer slack.
    ::prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
    // After the daemon's shared memory exists, so that it is locked too (MCL_CURRENT).
    if (lock_memory) (void)zenith::process::lock_process_memory_or_warn("zenith-canbus");
    std::fprintf(stderr, "zenith-canbus: listening on %s (%s, %lld bit/s)\n",
                 options.socket_path.c_str(), options.virtual_time ? "virtual time" : "real time",
                 static_cast<long long>(options.bitrate_bps));
    const int rc = daemon.run();
    g_daemon = nullptr;
    return rc;
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}
