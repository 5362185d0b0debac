#include "bench/replay/replay_session.hpp"

#include <fmt/format.h>
#include <signal.h>

#include <chrono>
#include <deque>
#include <map>
#include <optional>
#include <stdexcept>
#include <thread>

#include "acu.h"
#include "bench/run/child_process.hpp"
#include "bench/run/command_sender.hpp"
#include "can_frames/sim/daemon_process.hpp"
#include "can_frames/sim/frame_timing.hpp"
#include "can_frames/sim/sim_bus.hpp"
#include "tools/dds/contract/topics.hpp"
#include "tools/dds/domain_lease.hpp"
#include "tools/dds/entity.hpp"
#include "tools/dds/participant.hpp"

namespace zenith::bench::replay {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kS = 1'000'000'000;
constexpr std::int64_t kBitrateBps = 1'000'000;
constexpr std::string_view kReplayInterface = "zenith0";
// How often (bus time) the telemetry the replay does not use is taken out of its reader.
constexpr std::int64_t kDrainPeriodNs = 1 * kS;
using std::chrono::steady_clock;

bool is_sdo_request(const can::CanFrame& f) { return (f.id & 0x780) == 0x600 && f.len == 8; }
bool is_sdo_response(const can::CanFrame& f) { return (f.id & 0x780) == 0x580 && f.len == 8; }

// An SDO exchange is known by its node and the request's command, index and subindex.
std::uint64_t sdo_key(std::uint32_t node, const can::CanFrame& request) {
  return (static_cast<std::uint64_t>(node) << 32) |
         (static_cast<std::uint64_t>(request.data[0]) << 24) |
         (static_cast<std::uint64_t>(request.data[1]) << 16) |
         (static_cast<std::uint64_t>(request.data[2]) << 8) | request.data[3];
}

// The recorded answers, in the order the nodes gave them (kept: a few hundred at start-up).
std::map<std::uint64_t, std::deque<can::CanFrame>> recorded_answers(const RecordedLog& log) {
  std::map<std::uint64_t, std::deque<can::CanFrame>> out;
  std::map<std::uint32_t, can::CanFrame> pending;  // node -> its open request
  for (const LoggedFrame& f : log.frames) {
    if (is_sdo_request(f.frame)) pending[f.frame.id & 0x7F] = f.frame;
    if (is_sdo_response(f.frame)) {
      const std::uint32_t node = f.frame.id & 0x7F;
      // A node answers the latest request (a retried request is the same request).
      if (const auto it = pending.find(node); it != pending.end()) {
        out[sdo_key(node, it->second)].push_back(f.frame);
      }
    }
  }
  return out;
}

struct Timed {
  std::int64_t send_ns;
  can::CanFrame frame;
};

}  // namespace

std::int64_t log_time_offset_ns(const RecordedLog& log) {
  return log.start_ns >= 0 && log.start_ns < 60 * kS ? log.start_ns : 10 * kMs;
}

ReplayRun run_replay(const RecordedLog& log, const ReplayOptions& o) {
  ReplayRun run;
  run.offset_ns = log_time_offset_ns(log);
  // The plant's frames, each sent one transmission time early so that it ends on the bus when
  // the recorded one did (a log stamps the end of a frame), read from the log as they are due.
  auto logged = log.frames.begin();
  std::optional<Timed> next_timed;
  const auto next_plant_frame = [&] {
    next_timed.reset();
    for (; logged != log.frames.end(); ++logged) {
      const LoggedFrame& f = *logged;
      if (f.side != Side::kPlant || (o.answer_sdo && is_sdo_response(f.frame))) continue;
      const std::int64_t end = run.offset_ns + f.t_ns;
      next_timed =
          Timed{end - can::sim::bits_to_ns(can::sim::frame_bits(f.frame), kBitrateBps), f.frame};
      ++logged;
      return;
    }
  };
  next_plant_frame();
  // Case time (the commands') is the bus time of a bench log, and the log's time of a field log.
  const std::int64_t case_offset = run.offset_ns == log.start_ns ? 0 : run.offset_ns;
  auto answers = recorded_answers(log);
  const std::int64_t end_ns =
      run.offset_ns + (log.frames.empty() ? 0 : log.frames.back().t_ns) + 5 * kMs;

  const dds::DomainLease lease;
  dds::Participant participant(lease.id());
  CommandSender commands(participant);
  // The controller joins once readers of all its topics have matched.
  auto telemetry = dds::contract::make_typed_reader(participant, dds::contract::kAcuTelemetry);
  auto status = dds::contract::make_typed_reader(participant, dds::contract::kAcuStatus);
  can::sim::DaemonProcess daemon(o.canbus_path, true);
  can::sim::SimBusControl control(daemon.socket_path());
  can::BusOptions bo;
  bo.client_name = "replay";
  bo.receive_own_frames = true;  // replay.log holds the whole bus, as bus.log does
  can::sim::SimBus bus(daemon.socket_path(), bo);
  // Wake for the controller's SDO requests only; everything else queues with its time.
  const can::CanFilter sdo{0x600, 0x780};
  const can::CanFilter never{0x800, 0x1FFFFFFF};
  bus.set_wake_filters({o.answer_sdo ? &sdo : &never, 1});
  std::filesystem::create_directories(o.out_dir);
  std::vector<std::string> args{"--bus",
                                daemon.uri(),
                                "--dds-domain",
                                std::to_string(lease.id()),
                                "--wait-for-readers",
                                "1",
                                "--no-lock-memory",
                                "--mode",
                                o.mode};
  if (o.controller_config) {
    args.push_back("--config");
    args.push_back(o.controller_config->string());
  }
  auto acu =
      std::make_unique<ChildProcess>(o.controller_path, args, o.out_dir / "controller.stderr");
  control.start(2);
  const auto deadline = steady_clock::now() + std::chrono::seconds(30);
  for (;;) {
    int n = 0;
    for (const auto& c : control.statistics().clients) n += c.name == "acu" ? 1 : 0;
    if (n == 1) break;
    if (acu->exited())
      throw std::runtime_error("the controller exited at start (see controller.stderr)");
    if (steady_clock::now() > deadline)
      throw std::runtime_error("the controller did not join within 30 s");
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }

  const auto receive_until = [&](std::int64_t t) {
    can::TimedFrame f;
    for (;;) {
      const auto st = bus.receive(f, t);
      if (st == can::BusStatus::kTimeout) return;
      if (st != can::BusStatus::kOk) throw std::runtime_error("the bus ended");
      run.controller_frames.push_back({f.t_ns, f.frame, kReplayInterface, classify(f.frame), 0});
      if (!o.answer_sdo || !is_sdo_request(f.frame)) continue;
      auto it = answers.find(sdo_key(f.frame.id & 0x7F, f.frame));
      if (it == answers.end() || it->second.empty()) {
        ++run.sdo_unanswered;
        continue;
      }
      bus.send(it->second.front());
      it->second.pop_front();
      ++run.sdo_answered;
    }
  };
  // The same schedule as zenith-bench run: commands at mid-cycle 95 ms before they apply.
  std::vector<std::pair<std::int64_t, const Command*>> command_times;
  for (const Command& c : o.commands) {
    std::int64_t t = std::max<std::int64_t>(0, c.at_ns + case_offset - 95 * kMs);
    t = t - t % (10 * kMs) + 5 * kMs;
    command_times.push_back({t, &c});
  }
  // The replayed bus holds about the log's frames of both sides: room for them and a tenth more,
  // so that the recording is not copied as it grows.
  run.controller_frames.reserve((log.plant_frames + log.controller_frames) / 10 * 11 + 1024);
  std::size_t next_command = 0;
  std::vector<zenith_acu_AcuTelemetry> drained;
  std::int64_t next_drain_ns = 0;
  for (;;) {
    const std::int64_t tf = next_timed ? next_timed->send_ns : INT64_MAX;
    const std::int64_t tc =
        next_command < command_times.size() ? command_times[next_command].first : INT64_MAX;
    const std::int64_t t = std::min({tf, tc, end_ns});
    receive_until(t);
    if (t >= next_drain_ns) {
      // The telemetry reader is there for the controller to start; what it receives is not
      // used, and left in the reader it would grow its cache by 200 MB per hour replayed.
      while (telemetry.take(drained, 4096) > 0) drained.clear();
      next_drain_ns = t + kDrainPeriodNs;
    }
    if (t == end_ns && tf >= end_ns && tc >= end_ns) break;
    if (tc <= tf) {
      const Command& c = *command_times[next_command++].second;
      const auto answer = commands.send(c, case_offset);
      if (!answer.accepted) {
        throw std::runtime_error(fmt::format("the controller refused the command of {:.3f} s: {}",
                                             static_cast<double>(c.at_ns) * 1e-9, answer.reason));
      }
    } else {
      bus.send(next_timed->frame);
      ++run.plant_frames_sent;
      next_plant_frame();
    }
  }
  // The controller shuts down in virtual time.
  acu->signal(SIGTERM);
  for (int i = 0; i < 500 && !acu->exited(); ++i) {
    can::TimedFrame f;
    while (bus.receive(f, bus.clock().now_ns() + 10 * kMs) == can::BusStatus::kOk) {
    }
  }
  acu->stop();
  return run;
}

}  // namespace zenith::bench::replay
