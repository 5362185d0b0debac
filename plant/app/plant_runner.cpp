#include "plant/app/plant_runner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "can_frames/sim/sim_bus.hpp"
#include "plant/truth/truth_publisher.hpp"
#include "tools/process/stop_signal.hpp"

namespace zenith::plant {
namespace {

// In real time a receive must return now and then, so that a stop request is seen even while no
// node has a deadline (pre-operational, heartbeats off). In virtual time it costs 10 wake-ups per
// simulated second, and it is also when run-time fault commands are looked at.
constexpr std::int64_t kMaxWait_ns = 100'000'000;

}  // namespace

const char* to_string(RunEnd end) noexcept {
  switch (end) {
    case RunEnd::kStopRequested:
      return "stop requested";
    case RunEnd::kBusClosed:
      return "bus closed";
    case RunEnd::kEndTime:
      return "end time reached";
    case RunEnd::kBusError:
      return "bus error";
  }
  return "?";
}

// The core's frames go on the bus as they come (a frame due later is the node's timer: it was
// emitted at its instant).
class PlantRunner::BusOutput final : public PlantFrameOutput {
 public:
  BusOutput(can::Bus& bus, PlantRunStats& stats) : bus_(bus), stats_(stats) {}
  void send(const canopen::EmittedFrame& e) noexcept override {
    if (bus_.send(e.frame) == can::BusStatus::kOk) {
      ++stats_.frames_sent;
    } else {
      ++stats_.send_failures;
    }
  }

 private:
  can::Bus& bus_;
  PlantRunStats& stats_;
};

class PlantRunner::DdsTruth final : public TruthOutput {
 public:
  explicit DdsTruth(TruthPublisher& publisher) : publisher_(publisher) {}
  bool publish(TruthSample& truth) noexcept override { return publisher_.publish(truth); }
  bool event(std::int64_t t_ns, std::string_view kind, std::string_view target,
             std::string_view fault, std::string_view detail, double value) noexcept override {
    return publisher_.event(t_ns, kind, target, fault, detail, value);
  }

 private:
  TruthPublisher& publisher_;
};

PlantRunner::PlantRunner(const PlantSetup& setup, can::Bus& bus, TruthPublisher* truth,
                         can::sim::SimBusControl* bus_control)
    : bus_(bus),
      truth_(truth),
      bus_control_(bus_control),
      output_(std::make_unique<BusOutput>(bus, stats_)),
      dds_truth_(truth != nullptr ? std::make_unique<DdsTruth>(*truth) : nullptr),
      core_(setup, *output_, dds_truth_.get()) {
  bool bus_faults = false;
  for (const FaultSpec& f : setup.faults) {
    bus_faults = bus_faults || f.kind == FaultKind::kBusDrop || f.kind == FaultKind::kBusDelay ||
                 f.kind == FaultKind::kBusCorrupt;
  }
  if (bus_faults && bus_control_ == nullptr) {
    throw std::invalid_argument(fmt::format(
        "{}: bus faults (bus_drop, bus_delay, bus_corrupt) need the built-in bus (sim:PATH); "
        "the bus is {}",
        setup.source, bus.uri()));
  }
}

PlantRunner::~PlantRunner() = default;

PlantRunStats PlantRunner::stats() const noexcept {
  PlantRunStats st = stats_;
  st.core = core_.stats();
  return st;
}

void PlantRunner::install_bus_faults() {
  if (bus_control_ == nullptr) return;
  for (const FaultSpec& f : core_.faults().faults()) {
    can::sim::FaultRule rule;
    switch (f.kind) {
      case FaultKind::kBusDrop:
        rule.action = can::sim::FaultAction::kDrop;
        break;
      case FaultKind::kBusDelay:
        rule.action = can::sim::FaultAction::kDelay;
        rule.value = std::llround(f.value * 1e6);
        break;
      case FaultKind::kBusCorrupt:
        rule.action = can::sim::FaultAction::kCorrupt;
        rule.byte_index = 0;
        rule.value = static_cast<std::int64_t>(f.value);
        break;
      default:
        continue;
    }
    const auto leg = static_cast<std::size_t>(f.target.index);
    // Every frame of the node: its own COB-IDs and the master's to it carry its id in 7 bits.
    rule.filter_id = f.target.type == TargetType::kEncoder ? core_.setup().nodes.encoder_nodes[leg]
                                                           : core_.setup().nodes.drive_nodes[leg];
    rule.filter_mask = 0x7F;
    rule.start_ns = f.start_ns;
    rule.end_ns = f.end_ns == kNever ? INT64_MAX : f.end_ns;
    bus_control_->add_fault(rule);
  }
}

RunEnd PlantRunner::run(std::int64_t end_after_ns) {
  const std::int64_t now_ns = bus_.clock().now_ns();
  core_.start(now_ns);
  next_command_poll_ns_ = now_ns;
  install_bus_faults();
  core_.power_on();
  const std::int64_t end_ns = end_after_ns == kNever ? kNever : now_ns + end_after_ns;
  for (;;) {
    if (process::stop_requested()) return RunEnd::kStopRequested;
    const std::int64_t deadline = std::min(next_deadline(), end_ns);
    can::TimedFrame frame;
    const can::BusStatus status = bus_.receive(frame, deadline);
    ++stats_.wakeups;
    if (status == can::BusStatus::kOk) {
      ++stats_.frames_received;
      core_.on_frame(frame);
    } else if (status == can::BusStatus::kTimeout) {
      if (deadline >= end_ns) {
        core_.advance_to(end_ns);
        return RunEnd::kEndTime;
      }
      core_.on_deadline(deadline);
      poll_fault_commands(deadline);
    } else if (status == can::BusStatus::kClosed) {
      return RunEnd::kBusClosed;
    } else {
      return RunEnd::kBusError;
    }
  }
}

std::int64_t PlantRunner::next_deadline() const noexcept {
  // At most kMaxWait_ns after the model's time (its last event).
  return std::min(core_.next_deadline_ns(), core_.model_time_ns() + kMaxWait_ns);
}

void PlantRunner::poll_fault_commands(std::int64_t now_ns) {
  if (truth_ == nullptr || now_ns < next_command_poll_ns_) return;
  next_command_poll_ns_ = now_ns + kMaxWait_ns;
  for (const FaultCommandSample& c : truth_->take_fault_commands()) core_.command_fault(c, now_ns);
}

}  // namespace zenith::plant
