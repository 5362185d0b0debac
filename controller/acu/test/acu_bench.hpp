// Test support: the built-in bus in virtual time with a zenith-plant and a zenith-acu process,
// and the test as a third participant that holds the bus clock while it talks DDS to them
// (commands and acknowledgements, telemetry, status, the plant's truth). Since virtual time runs
// only while the test waits on the bus, every command takes effect at its at_ns whatever the
// DDS latency, and runs are repeatable.
#pragma once

#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "acu.h"
#include "bench/run/bus_flood.hpp"
#include "bench/run/child_process.hpp"
#include "bench/run/command_sender.hpp"
#include "can_frames/sim/daemon_process.hpp"
#include "can_frames/sim/frame_timing.hpp"
#include "can_frames/sim/sim_bus.hpp"
#include "plant/truth/truth_publisher.hpp"
#include "tools/dds/contract/topics.hpp"
#include "tools/dds/domain_lease.hpp"
#include "tools/dds/entity.hpp"

namespace zenith::acu_test {

inline constexpr std::int64_t kMs = 1'000'000;
inline constexpr std::int64_t kS = 1'000'000'000;

using bench::ChildProcess;

/// A child's exit status as a shell gives it (128 + signal when killed), or -2 while it runs.
inline int exit_status(ChildProcess& child) {
  if (!child.exited()) return -2;
  const int st = child.wait_status();
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

struct BenchOptions {
  const char* acu_path = ZENITH_ACU_PATH;  ///< the controller binary
  std::string plant_yaml = "profile: typical\n";
  std::vector<std::string> acu_args;  ///< extra zenith-acu arguments
  std::string acu_yaml;               ///< an ACU config file's text (empty: defaults)
  bool capture_acu_stderr = false;    ///< into a file (acu_stderr()) instead of the console
};

/// The bench's session pieces (bench/run: ChildProcess, CommandSender, FloodTopUp) with what
/// these tests need beyond a case: frames from the test's own node, a flood in virtual time,
/// plant faults over DDS, any signal to the ACU, its stderr captured.
class AcuBench {
 public:
  explicit AcuBench(const BenchOptions& options = {})
      : domain_(lease_.id()),
        participant_(domain_),
        daemon_(ZENITH_CANBUS_PATH, true),
        control_(daemon_.socket_path()),
        commands_(participant_),
        telemetry_(dds::contract::make_typed_reader(participant_, dds::contract::kAcuTelemetry)),
        status_(dds::contract::make_typed_reader(participant_, dds::contract::kAcuStatus)),
        truth_(dds::contract::make_typed_reader(participant_, dds::contract::kPlantTruth)),
        events_(dds::contract::make_typed_reader(participant_, dds::contract::kPlantEvent)),
        options_(options) {
    dir_ = daemon_.socket_path().substr(0, daemon_.socket_path().rfind('/'));
    write_file(dir_ + "/plant.yaml", options.plant_yaml);
    if (!options.acu_yaml.empty()) write_file(dir_ + "/acu.yaml", options.acu_yaml);
    keeper_ = std::make_unique<can::sim::SimBus>(daemon_.socket_path(), keeper_options());
    plant_ = std::make_unique<ChildProcess>(
        ZENITH_PLANT_PATH,
        std::vector<std::string>{"--bus", daemon_.uri(), "--config", dir_ + "/plant.yaml",
                                 "--dds-domain", std::to_string(domain_),
                                 "--wait-for-truth-readers", "1", "--quiet"},
        "");
    start_acu();
    control_.start(3);
    wait_for_clients(3);
  }

  ~AcuBench() {
    // Let the ACU shut down in virtual time, then the plant (it stops at its next wake-up,
    // which needs the clock to run: the keeper leaves the bus).
    if (acu_ && !acu_->exited()) stop_acu(SIGTERM);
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
    // Commands go to the new one's reader, not to a killed one's still matched.
    if (acu_) commands_.expect_new_reader();
    acu_ = std::make_unique<ChildProcess>(
        options_.acu_path, args, options_.capture_acu_stderr ? dir_ + "/acu.stderr" : "", true);
    acu_stopped_ = false;
  }

  /// What the ACU wrote to stderr so far (BenchOptions::capture_acu_stderr).
  std::string acu_stderr() const {
    std::ifstream in(dir_ + "/acu.stderr");
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

  /// Signals the ACU and keeps the clock running until it exits; its exit status.
  int stop_acu(int sig, std::int64_t max_virtual_ns = 10 * kS) {
    acu_->signal(sig);
    acu_stopped_ = true;
    const std::int64_t until = now() + max_virtual_ns;
    for (;;) {
      if (acu_->exited()) return exit_status(*acu_);
      if (now() >= until) {
        acu_->wait_exited(std::chrono::seconds(5));
        return exit_status(*acu_);
      }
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
      if (plant_->exited()) throw std::runtime_error("zenith-plant exited before joining the bus");
      if (!acu_stopped_ && acu_->exited()) {
        throw std::runtime_error("zenith-acu exited before joining the bus");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    throw std::runtime_error("the bus did not reach " + std::to_string(expected) +
                             " clients within 30 s");
  }

  std::int64_t now() { return keeper_->clock().now_ns(); }

  /// Lets virtual time run to t_ns, logging every frame on the bus.
  void run_until(std::int64_t t_ns) { record_until(t_ns, nullptr, 0); }
  void run_for(std::int64_t dt_ns) { run_until(now() + dt_ns); }

  /// Sends a frame from the test's own node (another node on the bus), now.
  void send(const can::CanFrame& frame) {
    if (keeper_->send(frame) != can::BusStatus::kOk) throw std::runtime_error("send refused");
  }

  /// Lets virtual time run to t_ns while the test's node floods the bus, as the bench's
  /// BusFlood does (FloodTopUp of 1 Mbit/s, stepped on the bus clock): `fraction` of the bus
  /// with frames of identifier `id`.
  void flood_until(std::int64_t t_ns, std::uint32_t id, double fraction) {
    bench::FloodTopUp flood(fraction, id, 1'000'000);
    const std::int64_t t0 = now();
    std::int64_t bits = 0;
    for (std::int64_t step = t0; step < t_ns; step += bench::FloodTopUp::kStepNs) {
      record_until(step, &bits, t0);
      const int n = flood.due(step - t0, bits);
      for (int i = 0; i < n; ++i) {
        if (keeper_->send(flood.next()) == can::BusStatus::kOk) bits += flood.frame_bits();
      }
    }
    run_until(t_ns);
  }

  /// Sends a command (the clock is held meanwhile) and waits for its first acknowledgement.
  zenith_acu_AcuCommandAck command(std::uint8_t kind, std::int64_t at_ns, double az_deg = 0,
                                   double el_deg = 0, std::uint8_t mode = 1,
                                   std::vector<zenith_acu_TrackPoint> points = {}) {
    zenith_acu_AcuCommand c{};
    c.kind = kind;
    c.at_ns = at_ns;
    c.az_deg = az_deg;
    c.el_deg = el_deg;
    c.mode = mode;
    c.points._buffer = points.data();
    c.points._length = static_cast<std::uint32_t>(points.size());
    c.points._maximum = c.points._length;
    c.points._release = false;
    return commands_.wait_ack(commands_.write(c));
  }

  /// The first ack (accepted/rejected) or, with final, the applied/refused one.
  zenith_acu_AcuCommandAck wait_ack(std::uint64_t command_seq, bool final) {
    return commands_.wait_ack(command_seq, final);
  }

  /// Telemetry received so far, after waiting (real time) until it covers the bus clock.
  const std::vector<zenith_acu_AcuTelemetry>& telemetry() {
    const std::int64_t t = now();
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    for (;;) {
      telemetry_.take(telemetry_log_, 100000);
      if (!telemetry_log_.empty() && telemetry_log_.back().t_ns + 10 * kMs > t - 10 * kMs) break;
      if (acu_stopped_ && acu_->exited()) break;  // stopped: nothing more will come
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
      const std::int64_t lag = acu_stopped_ ? 110 * kMs : 20 * kMs;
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
      fault_writer_ = dds::contract::make_writer(participant_, dds::contract::kPlantFaultCommand);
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
  ChildProcess& acu() { return *acu_; }
  ChildProcess& plant_process() { return *plant_; }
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

  /// Lets virtual time run to t_ns, logging every frame on the bus; with `bits`, adds the bits
  /// of those from since_ns on.
  void record_until(std::int64_t t_ns, std::int64_t* bits, std::int64_t since_ns) {
    can::TimedFrame f;
    for (;;) {
      const can::BusStatus st = keeper_->receive(f, t_ns);
      if (st == can::BusStatus::kTimeout) return;
      if (st != can::BusStatus::kOk) throw std::runtime_error("bus ended");
      frames_.push_back(f);
      if (bits != nullptr && f.t_ns >= since_ns) *bits += can::sim::frame_bits(f.frame);
    }
  }

  dds::DomainLease lease_;  // first: the domain is ours while the bench lives
  dds_domainid_t domain_;
  dds::Participant participant_;
  can::sim::DaemonProcess daemon_;
  can::sim::SimBusControl control_;
  bench::CommandSender commands_;
  dds::Entity fault_writer_;
  dds::Reader<zenith_acu_AcuTelemetry> telemetry_;
  dds::Reader<zenith_acu_AcuStatus> status_;
  dds::Reader<plant::TruthSample> truth_;
  dds::Reader<plant::TruthEvent> events_;
  BenchOptions options_;
  std::string dir_;
  std::unique_ptr<can::sim::SimBus> keeper_;
  std::unique_ptr<ChildProcess> plant_, acu_;
  bool acu_stopped_ = false;  ///< stop_acu signalled it: it is meant to go
  std::vector<can::TimedFrame> frames_;
  std::vector<zenith_acu_AcuTelemetry> telemetry_log_;
  std::vector<zenith_acu_AcuStatus> status_log_;
  std::vector<plant::TruthSample> truth_log_;
  std::vector<plant::TruthEvent> event_log_;
  std::uint64_t fault_seq_ = 0;
};

}  // namespace zenith::acu_test
