// CaseSession's children: the plant's and the controller's processes started, and waited for
// until they are up (joined the bus in virtual time; ready for commands in real time).
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "bench/run/case_session.hpp"
#include "bench/run/interrupt.hpp"
#include "bench/run/placement.hpp"

namespace zenith::bench {
namespace {

using std::chrono::steady_clock;

// Virtual time: truth and telemetry samples per wake-up of the writers' threads in the plant
// and the controller (their --dds-batch): 1 s of case time, about 5 ms of wall time, which the
// writers' own 5 ms wake-up bounds anyway. A pinned pass runs 7 % faster than with 10 (each
// batch is a round of packets, a wake-up of the bench's receive thread and acknowledgements).
constexpr int kVirtualDdsBatch = 100;

// Ready for commands: pointing, which the controller does by itself once its drives are
// enabled (in standby they may still be disabled, and point-to is refused there).
bool operational(std::uint8_t state) {
  return state == zenith_acu_kStateHolding || state == zenith_acu_kStateTracking;
}

}  // namespace

void CaseSession::wait_for_plant() {
  const auto deadline = steady_clock::now() + std::chrono::seconds(30);
  while (heartbeats_.load() == 0) {
    throw_if_exited("at start");
    if (interrupted()) throw Interrupted();
    if (steady_clock::now() > deadline) {
      throw std::runtime_error("the plant sent no boot-up or heartbeat within 30 s");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void CaseSession::spawn_plant() {
  std::vector<std::string> plant_args{"--bus",
                                      bus_uri_,
                                      "--config",
                                      (options_.dir / "plant.yaml").string(),
                                      "--dds-domain",
                                      std::to_string(options_.dds_domain),
                                      "--wait-for-truth-readers",
                                      "1"};
  if (virtual_) {
    plant_args.push_back("--dds-batch");
    plant_args.push_back(std::to_string(kVirtualDdsBatch));
  } else if (case_.placement.lock_memory) {
    plant_args.push_back("--lock-memory");
  }
  plant_ = std::make_unique<ChildProcess>(options_.plant_path, plant_args,
                                          options_.dir / "plant.stderr");
}

void CaseSession::start_controller() {
  spawn_controller();
  finish_controller_start();
}

void CaseSession::spawn_controller() {
  std::vector<std::string> args{
      "--bus",
      bus_uri_,
      "--dds-domain",
      std::to_string(options_.dds_domain),
      "--wait-for-readers",
      "1",
      "--mode",
      case_.controller_mode == ControllerMode::kJoint ? "joint" : "workspace"};
  // Real time: the case's placement, which the controller applies to its loop itself.
  const Placement& pl = case_.placement;
  if (virtual_ || !pl.lock_memory) args.push_back("--no-lock-memory");
  // Batched telemetry reaches rotctld up to a batch late: a station's get_pos would answer
  // where the antenna was 10 cycles ago, which no controller in the field does.
  if (virtual_ && !case_.rotctld) {
    args.push_back("--dds-batch");
    args.push_back(std::to_string(kVirtualDdsBatch));
  }
  if (!virtual_ && pl.controller) {
    args.push_back("--rt-priority");
    args.push_back(std::to_string(pl.controller->priority));
    if (!pl.controller->cpus.empty()) {
      args.push_back("--cpus");
      args.push_back(cpu_list_text(pl.controller->cpus));
    }
  }
  if (options_.acu_config) {
    args.push_back("--config");
    args.push_back((options_.dir / "acu.yaml").string());
  }
  // Before it can match: what matches from here on is the new controller's reader.
  if (acu_starts_ > 0) commands_.expect_new_reader();
  acu_ = std::make_unique<ChildProcess>(options_.controller_path, args,
                                        options_.dir / "controller.stderr", acu_starts_ > 0);
  acu_killed_ = false;
}

void CaseSession::finish_controller_start() {
  if (virtual_ && acu_starts_ == 0) control_->start(3);
  ++acu_starts_;
  wait_for_controller();
  if (acu_starts_ > 1) {  // a restart: its memory is the new process's
    const auto it = std::find_if(memory_.begin(), memory_.end(),
                                 [](const auto& m) { return m.first == "controller"; });
    if (it != memory_.end()) it->second = MemoryTrace{process_memory(acu_->pid()), {}, {}};
    controller_warm_at_ns_ =
        now() + std::min(kMemoryWarmNs, static_cast<std::int64_t>(case_.duration_s * 1e8));
  }
  const Placement& pl = case_.placement;
  if (!virtual_ && pl.controller) {
    notes_.push_back(
        fmt::format("placement: controller asked CPUs {} priority {} for its loop: {}",
                    pl.controller->cpus.empty() ? "any" : cpu_list_text(pl.controller->cpus),
                    pl.controller->priority, describe_threads(acu_->pid())));
  }
}

bool CaseSession::controller_on_bus() {
  for (const auto& cl : control_->statistics().clients) {
    if (cl.name == "acu") return true;
  }
  return false;
}

void CaseSession::wait_for_controller() {
  const auto deadline = steady_clock::now() + std::chrono::seconds(30);
  if (virtual_) {
    // Joined: the daemon lists it (the clock is held by us meanwhile).
    for (;;) {
      int n = 0;
      for (const auto& cl : control_->statistics().clients) {
        n += (cl.name == "plant" || cl.name == "acu" || cl.name == "test") ? 1 : 0;
      }
      if (n == 3) return;
      throw_if_exited("at start");
      if (interrupted()) throw Interrupted();
      if (steady_clock::now() > deadline) {
        throw std::runtime_error("the plant and the controller did not join the bus within 30 s");
      }
      // Every case waits here for both to come up: a look each millisecond.
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  // Real time: up once its telemetry says it is ready for commands.
  const std::size_t before = telemetry_raw_.size();
  for (;;) {
    telemetry_.take(telemetry_raw_, 1'000'000);
    for (std::size_t i = before; i < telemetry_raw_.size(); ++i) {
      if (operational(telemetry_raw_[i].state)) return;
    }
    throw_if_exited("at start");
    if (interrupted()) throw Interrupted();
    if (steady_clock::now() > deadline) {
      throw std::runtime_error("the controller was not ready for commands within 30 s");
    }
    telemetry_.wait(std::chrono::milliseconds(20));
  }
}

}  // namespace zenith::bench
