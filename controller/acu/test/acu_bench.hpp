// Test support: the built-in bus in virtual time with a zenith-plant and a zenith-acu process,
// and the test as a third participant that holds the bus clock while it talks DDS to them
// (commands and acknowledgements, telemetry, status, the plant's truth). Since virtual time runs
// only while the test waits on the bus, every command takes effect at its at_ns whatever the
// DDS latency, and runs are repeatable.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "acu.h"
#include "can_frames/sim/daemon_process.hpp"
#include "can_frames/sim/frame_timing.hpp"
#include "can_frames/sim/sim_bus.hpp"
#include "controller/acu/acu_dds.hpp"
#include "plant/truth/truth_publisher.hpp"
#include "tools/dds/domain_lease.hpp"
#include "tools/dds/entity.hpp"

extern char** environ;

namespace zenith::acu_test {

inline constexpr std::int64_t kMs = 1'000'000;
inline constexpr std::int64_t kS = 1'000'000'000;

/// A child process; SIGTERM, then SIGKILL, when the object goes.
class Child {
 public:
  /// `stderr_path`: where its stderr goes (appended); empty: this process's.
  Child(const std::string& path, std::vector<std::string> args,
        const std::string& stderr_path = {}) {
    args.insert(args.begin(), path);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    // Only stdio goes along: inherited DDS sockets of this process would be shared with the
    // child and could swallow discovery traffic meant for the test.
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addclosefrom_np(&actions, 3);
    if (!stderr_path.empty()) {
      posix_spawn_file_actions_addopen(&actions, 2, stderr_path.c_str(),
                                       O_WRONLY | O_CREAT | O_APPEND, 0644);
    }
    const int rc = posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) throw std::runtime_error("cannot start " + path);
  }
  ~Child() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      if (wait_exit(std::chrono::seconds(5)) == -2) {
        kill(pid_, SIGKILL);
        waitpid(pid_, nullptr, 0);
      }
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  void signal(int sig) const {
    if (pid_ > 0) kill(pid_, sig);
  }
  bool running() const { return pid_ > 0; }
  /// Exit status (128 + signal when killed), or -2 on timeout.
  int wait_exit(std::chrono::milliseconds timeout) {
    if (pid_ <= 0) return status_;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      int st = 0;
      if (waitpid(pid_, &st, WNOHANG) == pid_) {
        pid_ = -1;
        status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        return status_;
      }
      if (std::chrono::steady_clock::now() >= deadline) return -2;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }

 private:
  pid_t pid_ = -1;
  int status_ = -1;
};

struct BenchOptions {
  const char* acu_path = ZENITH_ACU_PATH;  ///< the controller binary
  std::string plant_yaml = "profile: typical\n";
  std::vector<std::string> acu_args;  ///< extra zenith-acu arguments
  std::string acu_yaml;               ///< an ACU config file's text (empty: defaults)
  bool capture_acu_stderr = false;    ///< into a file (acu_stderr()) instead of the console
};

class AcuBench {
 public:
  explicit AcuBench(const BenchOptions& options = {})
      : domain_(lease_.id()),
        participant_(domain_),
        daemon_(ZENITH_CANBUS_PATH, true),
        control_(daemon_.socket_path()),
        command_writer_(dds::make_writer(participant_, zenith_acu_AcuCommand_desc,
                                         ctl::kAcuCommandTopic, dds::reliable_stream_qos().get())),
        telemetry_(participant_, zenith_acu_AcuTelemetry_desc, ctl::kAcuTelemetryTopic,
                   dds::reliable_stream_qos().get()),
        acks_(participant_, zenith_acu_AcuCommandAck_desc, ctl::kAcuAckTopic,
              dds::reliable_stream_qos().get()),
        status_(participant_, zenith_acu_AcuStatus_desc, ctl::kAcuStatusTopic,
                dds::latest_state_qos().get()),
        truth_(participant_, zenith_plant_PlantTruth_desc, plant::kTruthTopic,
               dds::reliable_stream_qos().get()),
        events_(participant_, zenith_plant_PlantEvent_desc, plant::kEventTopic,
                dds::reliable_stream_qos().get()),
        options_(options) {
    dir_ = daemon_.socket_path().substr(0, daemon_.socket_path().rfind('/'));
    write_file(dir_ + "/plant.yaml", options.plant_yaml);
    if (!options.acu_yaml.empty()) write_file(dir_ + "/acu.yaml", options.acu_yaml);
    keeper_ = std::make_unique<can::sim::SimBus>(daemon_.socket_path(), keeper_options());
    plant_ = std::make_unique<Child>(
        ZENITH_PLANT_PATH,
        std::vector<std::string>{"--bus", daemon_.uri(), "--config", dir_ + "/plant.yaml",
                                 "--dds-domain", std::to_string(domain_),
                                 "--wait-for-truth-readers", "1", "--quiet"});
    start_acu();
    control_.start(3);
    wait_for_clients(3);
  }

  ~AcuBench() {
    // Let the ACU shut down in virtual time, then the plant (it stops at its next wake-up,
    // which needs the clock to run: the keeper leaves the bus).
    if (acu_ && acu_->running()) stop_acu(SIGTERM);
    keeper_.reset();
    plant_.reset();
  }

  /// Starts (another) zenith-acu; it joins the bus once its DDS readers matched ours.
  void start_acu() {
    std::vector<std::string> args{
        "--bus", daemon_.uri(),      "--dds-domain", std::to_string(domain_), "--wait-for-readers",
        "1",     "--no-lock-memory", "--quiet"};
    if (!options_.acu_yaml.empty()) {
      args.push_back("--config");
      args.push_back(dir_ + "/acu.yaml");
    }
    for (const auto& a : options_.acu_args) args.push_back(a);
    acu_ = std::make_unique<Child>(options_.acu_path, args,
                                   options_.capture_acu_stderr ? dir_ + "/acu.stderr" : "");
  }

  /// What the ACU wrote to stderr so far (BenchOptions::capture_acu_stderr).
  std::string acu_stderr() const {
    std::ifstream in(dir_ + "/acu.stderr");
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

  /// Signals the ACU and keeps the clock running until it exits; its exit status.
  int stop_acu(int sig, std::int64_t max_virtual_ns = 10 * kS) {
    acu_->signal(sig);
    const std::int64_t until = now() + max_virtual_ns;
    for (;;) {
      const int st = acu_->wait_exit(std::chrono::milliseconds(0));
      if (st != -2) return st;
      if (now() >= until) return acu_->wait_exit(std::chrono::seconds(5));
      run_for(10 * kMs);
    }
  }

  /// Waits (in real time) until that many clients have joined the bus, failing at once when
  /// the plant or the ACU exits first (a bad config): the clock would never start.
  void wait_for_clients(int expected) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (std::chrono::steady_clock::now() < deadline) {
      int participants = 0;  // the control connections are clients too
      for (const auto& c : control_.statistics().clients) {
        participants += (c.name == "plant" || c.name == "acu" || c.name == "test") ? 1 : 0;
      }
      if (participants == expected) return;
      if (plant_->running() && plant_->wait_exit(std::chrono::milliseconds(0)) != -2) {
        throw std::runtime_error("zenith-plant exited before joining the bus");
      }
      if (acu_->running() && acu_->wait_exit(std::chrono::milliseconds(0)) != -2) {
        throw std::runtime_error("zenith-acu exited before joining the bus");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    throw std::runtime_error("the bus did not reach " + std::to_string(expected) +
                             " clients within 30 s");
  }

  std::int64_t now() { return keeper_->clock().now_ns(); }

  /// Lets virtual time run to t_ns, logging every frame on the bus.
  void run_until(std::int64_t t_ns) {
    can::TimedFrame f;
    for (;;) {
      const can::BusStatus st = keeper_->receive(f, t_ns);
      if (st == can::BusStatus::kOk) {
        frames_.push_back(f);
        continue;
      }
      if (st == can::BusStatus::kTimeout) return;
      throw std::runtime_error("bus ended");
    }
  }
  void run_for(std::int64_t dt_ns) { run_until(now() + dt_ns); }

  /// Sends a frame from the test's own node (another node on the bus), now.
  void send(const can::CanFrame& frame) {
    if (keeper_->send(frame) != can::BusStatus::kOk) throw std::runtime_error("send refused");
  }

  /// Lets virtual time run to t_ns while the test's node floods the bus, as the bench's
  /// BusFlood does: every millisecond it tops the bus up to `fraction` of its 1 Mbit/s (every
  /// frame on the bus counted since the flood began) with 8-byte frames of identifier `id`, at
  /// most 12 at once.
  void flood_until(std::int64_t t_ns, std::uint32_t id, double fraction) {
    constexpr std::int64_t kStepNs = kMs;
    constexpr int kMaxBurst = 12;
    can::CanFrame flood{};
    flood.id = id;
    flood.len = 8;
    const int flood_bits = can::sim::frame_bits(flood);
    const std::int64_t t0 = now();
    std::int64_t bits = 0;
    std::uint8_t counter = 0;
    for (std::int64_t step = t0; step < t_ns; step += kStepNs) {
      can::TimedFrame f;
      for (;;) {
        const can::BusStatus st = keeper_->receive(f, step);
        if (st == can::BusStatus::kTimeout) break;
        if (st != can::BusStatus::kOk) throw std::runtime_error("bus ended");
        frames_.push_back(f);
        if (f.t_ns >= t0) bits += can::sim::frame_bits(f.frame);
      }
      const double wanted = fraction * 1e6 * static_cast<double>(step - t0) * 1e-9;
      const int n = std::clamp(static_cast<int>((wanted - static_cast<double>(bits)) / flood_bits),
                               0, kMaxBurst);
      for (int i = 0; i < n; ++i) {
        flood.data[0] = counter++;
        if (keeper_->send(flood) == can::BusStatus::kOk) bits += flood_bits;
      }
    }
    run_until(t_ns);
  }

  /// Sends a command (the clock is held meanwhile) and waits for its first acknowledgement.
  zenith_acu_AcuCommandAck command(std::uint8_t kind, std::int64_t at_ns, double az_deg = 0,
                                   double el_deg = 0, std::uint8_t mode = 1,
                                   std::vector<zenith_acu_TrackPoint> points = {}) {
    if (!dds::wait_for_matches(command_writer_.get(), 1, std::chrono::seconds(10))) {
      throw std::runtime_error("no command reader");
    }
    zenith_acu_AcuCommand c{};
    c.seq = ++command_seq_;
    c.kind = kind;
    c.at_ns = at_ns;
    c.az_deg = az_deg;
    c.el_deg = el_deg;
    c.mode = mode;
    c.points._buffer = points.data();
    c.points._length = static_cast<std::uint32_t>(points.size());
    c.points._maximum = c.points._length;
    c.points._release = false;
    if (dds_write(command_writer_.get(), &c) != DDS_RETCODE_OK) {
      throw std::runtime_error("command write failed");
    }
    return wait_ack(c.seq, false);
  }

  /// The first ack (accepted/rejected) or, with final, the applied/refused one.
  zenith_acu_AcuCommandAck wait_ack(std::uint64_t command_seq, bool final) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    for (;;) {
      acks_.take(ack_log_);
      for (const auto& a : ack_log_) {
        const bool is_final =
            a.result == zenith_acu_kAckApplied || a.result == zenith_acu_kAckRefused;
        if (a.command_seq == command_seq &&
            (is_final == final || a.result == zenith_acu_kAckRejected)) {
          return a;
        }
      }
      if (std::chrono::steady_clock::now() > deadline) throw std::runtime_error("no ack");
      acks_.wait(std::chrono::milliseconds(50));
    }
  }

  /// Telemetry received so far, after waiting (real time) until it covers the bus clock.
  const std::vector<zenith_acu_AcuTelemetry>& telemetry() {
    const std::int64_t t = now();
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    for (;;) {
      telemetry_.take(telemetry_log_, 100000);
      if (!telemetry_log_.empty() && telemetry_log_.back().t_ns + 10 * kMs > t - 10 * kMs) break;
      if (!acu_->running()) break;  // killed: nothing more will come
      if (std::chrono::steady_clock::now() > deadline) break;
      telemetry_.wait(std::chrono::milliseconds(20));
    }
    return telemetry_log_;
  }
  const std::vector<plant::TruthSample>& truth() {
    const std::int64_t t = now();
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    for (;;) {
      truth_.take(truth_log_, 100000);
      // With the ACU's SYNC the plant publishes every cycle; without it, it wakes (and
      // publishes) only every 100 ms.
      const std::int64_t lag = acu_ && acu_->running() ? 20 * kMs : 110 * kMs;
      if (!truth_log_.empty() && truth_log_.back().t_ns + lag >= t) break;
      if (std::chrono::steady_clock::now() > deadline) break;
      truth_.wait(std::chrono::milliseconds(20));
    }
    return truth_log_;
  }
  const std::vector<plant::TruthEvent>& events() {
    events_.take(event_log_, 10000);
    return event_log_;
  }
  std::vector<zenith_acu_AcuStatus> statuses() {
    std::vector<zenith_acu_AcuStatus> s;
    status_.take(s);
    for (const auto& x : s) status_log_.push_back(x);
    return status_log_;
  }
  /// The newest telemetry sample (after telemetry()).
  const zenith_acu_AcuTelemetry& latest() {
    const auto& t = telemetry();
    if (t.empty()) throw std::runtime_error("no telemetry");
    return t.back();
  }

  /// Holds virtual time and sends a fault to the plant, taking effect at at_ns.
  void plant_fault(const std::string& target, const std::string& kind, std::int64_t at_ns,
                   std::int64_t duration_ns, double value = 0, std::uint32_t code = 0) {
    if (!fault_writer_.get()) {
      fault_writer_ = dds::make_writer(participant_, zenith_plant_PlantFaultCommand_desc,
                                       plant::kFaultCommandTopic, dds::reliable_stream_qos().get());
      if (!dds::wait_for_matches(fault_writer_.get(), 1, std::chrono::seconds(10))) {
        throw std::runtime_error("no fault command reader");
      }
    }
    plant::FaultCommandSample f{};
    f.seq = ++fault_seq_;
    f.at_ns = at_ns;
    f.duration_ns = duration_ns;
    dds::copy_bounded(f.target, target);
    dds::copy_bounded(f.kind, kind);
    f.value = value;
    f.code = code;
    dds_write(fault_writer_.get(), &f);
    // The plant polls its fault commands every 100 ms of bus time: give it the time to see
    // it, in real time, before the clock moves (the fault starts at at_ns whatever the delay).
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }

  const std::vector<can::TimedFrame>& frames() const { return frames_; }
  Child& acu() { return *acu_; }
  Child& plant_process() { return *plant_; }
  can::sim::SimBusControl& control() { return control_; }

 private:
  static can::BusOptions keeper_options() {
    can::BusOptions o;
    o.client_name = "test";
    return o;
  }
  static void write_file(const std::string& path, const std::string& text) {
    std::ofstream out(path);
    out << text;
  }

  dds::DomainLease lease_;  // first: the domain is ours while the bench lives
  dds_domainid_t domain_;
  dds::Participant participant_;
  can::sim::DaemonProcess daemon_;
  can::sim::SimBusControl control_;
  dds::Entity command_writer_, fault_writer_;
  dds::Reader<zenith_acu_AcuTelemetry> telemetry_;
  dds::Reader<zenith_acu_AcuCommandAck> acks_;
  dds::Reader<zenith_acu_AcuStatus> status_;
  dds::Reader<plant::TruthSample> truth_;
  dds::Reader<plant::TruthEvent> events_;
  BenchOptions options_;
  std::string dir_;
  std::unique_ptr<can::sim::SimBus> keeper_;
  std::unique_ptr<Child> plant_, acu_;
  std::vector<can::TimedFrame> frames_;
  std::vector<zenith_acu_AcuTelemetry> telemetry_log_;
  std::vector<zenith_acu_AcuCommandAck> ack_log_;
  std::vector<zenith_acu_AcuStatus> status_log_;
  std::vector<plant::TruthSample> truth_log_;
  std::vector<plant::TruthEvent> event_log_;
  std::uint64_t command_seq_ = 0, fault_seq_ = 0;
};

}  // namespace zenith::acu_test
