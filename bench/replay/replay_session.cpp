#include "bench/replay/replay_session.hpp"

#include <fmt/format.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <thread>
#include <utility>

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

// The recorded responses of each SDO exchange (by sdo_key).
using SdoAnswers = std::map<std::uint64_t, std::deque<can::CanFrame>>;

// The recorded answers, in the order the nodes gave them (kept: a few hundred at start-up).
SdoAnswers recorded_answers(const RecordedLog& log) {
  SdoAnswers out;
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

// Wake for the controller's SDO requests only; everything else queues with its time.
constexpr can::CanFilter kSdoRequests{0x600, 0x780};
constexpr can::CanFilter kNever{0x800, 0x1FFFFFFF};

struct Timed {
  std::int64_t send_ns;
  can::CanFrame frame;
};

// The plant's frames, each sent one transmission time early so that it ends on the bus when the
// recorded one did (a log stamps the end of a frame), read from the log as they are due. The
// SDO responses are left out when the controller's requests get answers instead.
class PlantFrames {
 public:
  PlantFrames(const RecordedLog& log, std::int64_t offset_ns, bool answer_sdo)
      : log_(log), logged_(log.frames.begin()), offset_ns_(offset_ns), answer_sdo_(answer_sdo) {
    advance();
  }
  /// The next frame to send, or nullptr after the last.
  const Timed* next() const { return next_ ? &*next_ : nullptr; }
  void advance() {
    next_.reset();
    for (; logged_ != log_.frames.end(); ++logged_) {
      const LoggedFrame& f = *logged_;
      if (f.side != Side::kPlant || (answer_sdo_ && is_sdo_response(f.frame))) continue;
      const std::int64_t end = offset_ns_ + f.t_ns;
      next_ =
          Timed{end - can::sim::bits_to_ns(can::sim::frame_bits(f.frame), kBitrateBps), f.frame};
      ++logged_;
      return;
    }
  }

 private:
  const RecordedLog& log_;
  LogFrames::iterator logged_;
  const std::int64_t offset_ns_;
  const bool answer_sdo_;
  std::optional<Timed> next_;
};

can::BusOptions replay_bus_options() {
  can::BusOptions bo;
  bo.client_name = "replay";
  bo.receive_own_frames = true;  // replay.log holds the whole bus, as bus.log does
  return bo;
}

std::vector<std::string> controller_args(const ReplayOptions& o, const std::string& bus_uri,
                                         int dds_domain) {
  std::vector<std::string> args{"--bus",
                                bus_uri,
                                "--dds-domain",
                                std::to_string(dds_domain),
                                "--wait-for-readers",
                                "1",
                                "--no-lock-memory",
                                "--mode",
                                o.mode};
  if (o.controller_config) {
    args.push_back("--config");
    args.push_back(o.controller_config->string());
  }
  return args;
}

// The replay's processes and endpoints, in the order they start (they end in reverse): the
// bench's DDS participant and readers, the bus and the controller under test, joined.
struct ReplayProcesses {
  explicit ReplayProcesses(const ReplayOptions& o)
      : participant(lease.id()),
        commands(participant),
        // The controller joins once readers of all its topics have matched.
        telemetry(dds::contract::make_typed_reader(participant, dds::contract::kAcuTelemetry)),
        status(dds::contract::make_typed_reader(participant, dds::contract::kAcuStatus)),
        daemon(o.canbus_path, true),
        control(daemon.socket_path()),
        bus(daemon.socket_path(), replay_bus_options()) {
    bus.set_wake_filters({o.answer_sdo ? &kSdoRequests : &kNever, 1});
    std::filesystem::create_directories(o.out_dir);
    acu = std::make_unique<ChildProcess>(o.controller_path,
                                         controller_args(o, daemon.uri(), lease.id()),
                                         o.out_dir / "controller.stderr");
    control.start(2);
    wait_for_controller();
  }

  void wait_for_controller() {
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
  }

  // The controller shuts down in virtual time.
  void stop_controller() {
    acu->signal(SIGTERM);
    for (int i = 0; i < 500 && !acu->exited(); ++i) {
      can::TimedFrame f;
      while (bus.receive(f, bus.clock().now_ns() + 10 * kMs) == can::BusStatus::kOk) {
      }
    }
    acu->stop();
  }

  const dds::DomainLease lease;
  dds::Participant participant;
  CommandSender commands;
  dds::Reader<dds::contract::AcuTelemetrySample> telemetry;
  dds::Reader<dds::contract::AcuStatusSample> status;
  can::sim::DaemonProcess daemon;
  can::sim::SimBusControl control;
  can::sim::SimBus bus;
  std::unique_ptr<ChildProcess> acu;
};

// The same schedule as zenith-bench run: commands at mid-cycle 95 ms before they apply.
std::vector<std::pair<std::int64_t, const Command*>> command_times(
    const std::vector<Command>& commands, std::int64_t case_offset) {
  std::vector<std::pair<std::int64_t, const Command*>> times;
  for (const Command& c : commands) {
    std::int64_t t = std::max<std::int64_t>(0, c.at_ns + case_offset - 95 * kMs);
    t = t - t % (10 * kMs) + 5 * kMs;
    times.push_back({t, &c});
  }
  return times;
}

// The replay from the log's first frame to its last: the plant's frames and the case's commands
// at their times, and what the controller sends recorded (its SDO requests answered from the
// log with --sdo answer).
class Replayer {
 public:
  Replayer(const RecordedLog& log, const ReplayOptions& o, ReplayRun& run)
      : o_(o),
        run_(run),
        plant_(log, run.offset_ns, o.answer_sdo),
        // Case time (the commands') is the bus time of a bench log, and the log's time of a
        // field log.
        case_offset_(run.offset_ns == log.start_ns ? 0 : run.offset_ns),
        answers_(recorded_answers(log)),
        end_ns_(run.offset_ns + (log.frames.empty() ? 0 : log.frames.back().t_ns) + 5 * kMs),
        p_(o),
        command_times_(command_times(o.commands, case_offset_)) {
    // The replayed bus holds about the log's frames of both sides: room for them and a tenth
    // more, so that the recording is not copied as it grows.
    run.controller_frames.reserve((log.plant_frames + log.controller_frames) / 10 * 11 + 1024);
  }

  void play();
  void stop_controller() { p_.stop_controller(); }

 private:
  void receive_until(std::int64_t t);
  void send_command();

  const ReplayOptions& o_;
  ReplayRun& run_;
  PlantFrames plant_;
  const std::int64_t case_offset_;
  SdoAnswers answers_;
  const std::int64_t end_ns_;
  ReplayProcesses p_;
  const std::vector<std::pair<std::int64_t, const Command*>> command_times_;
  std::size_t next_command_ = 0;
  std::vector<zenith_acu_AcuTelemetry> drained_;
  std::int64_t next_drain_ns_ = 0;
};

void Replayer::play() {
  for (;;) {
    const Timed* frame = plant_.next();
    const std::int64_t tf = frame ? frame->send_ns : INT64_MAX;
    const std::int64_t tc =
        next_command_ < command_times_.size() ? command_times_[next_command_].first : INT64_MAX;
    const std::int64_t t = std::min({tf, tc, end_ns_});
    receive_until(t);
    if (t >= next_drain_ns_) {
      // The telemetry reader is there for the controller to start; what it receives is not
      // used, and left in the reader it would grow its cache by 200 MB per hour replayed.
      while (p_.telemetry.take(drained_, 4096) > 0) drained_.clear();
      next_drain_ns_ = t + kDrainPeriodNs;
    }
    if (t == end_ns_ && tf >= end_ns_ && tc >= end_ns_) break;
    if (tc <= tf) {
      send_command();
    } else {
      p_.bus.send(frame->frame);
      ++run_.plant_frames_sent;
      plant_.advance();
    }
  }
}

void Replayer::send_command() {
  const Command& c = *command_times_[next_command_++].second;
  const auto answer = p_.commands.send(c, case_offset_);
  if (!answer.accepted) {
    throw std::runtime_error(fmt::format("the controller refused the command of {:.3f} s: {}",
                                         static_cast<double>(c.at_ns) * 1e-9, answer.reason));
  }
}

// What the controller sends until bus time t, recorded; with --sdo answer, each SDO request
// answered with the recorded node's next answer to it.
void Replayer::receive_until(std::int64_t t) {
  can::TimedFrame f;
  for (;;) {
    const auto st = p_.bus.receive(f, t);
    if (st == can::BusStatus::kTimeout) return;
    if (st != can::BusStatus::kOk) throw std::runtime_error("the bus ended");
    run_.controller_frames.push_back({f.t_ns, f.frame, kReplayInterface, classify(f.frame), 0});
    if (!o_.answer_sdo || !is_sdo_request(f.frame)) continue;
    auto it = answers_.find(sdo_key(f.frame.id & 0x7F, f.frame));
    if (it == answers_.end() || it->second.empty()) {
      ++run_.sdo_unanswered;
      continue;
    }
    p_.bus.send(it->second.front());
    it->second.pop_front();
    ++run_.sdo_answered;
  }
}

}  // namespace

std::int64_t log_time_offset_ns(const RecordedLog& log) {
  return log.start_ns >= 0 && log.start_ns < 60 * kS ? log.start_ns : 10 * kMs;
}

ReplayRun run_replay(const RecordedLog& log, const ReplayOptions& o) {
  ReplayRun run;
  run.offset_ns = log_time_offset_ns(log);
  Replayer replayer(log, o, run);
  replayer.play();
  replayer.stop_controller();
  return run;
}

}  // namespace zenith::bench::replay
