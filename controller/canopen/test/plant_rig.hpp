// The master against the real plant: three EncoderNodes and three DriveNodes on an
// InProcessBus, a drive "physics" that follows the latched CSP target, and helpers to run 10 ms
// cycles. Every master call made through the rig is counted for allocations.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "can_frames/frames/nmt.hpp"
#include "controller/canopen/canopen_master.hpp"
#include "controller/canopen/test/in_process_bus.hpp"
#include "plant/canopen/drive_node.hpp"
#include "plant/canopen/encoder_node.hpp"

namespace zenith::ctl::canopen::testing {

inline constexpr std::int64_t kCycleNs = 10 * kMs;

/// Counts the test sets; the encoder reads them at its physical resolution.
struct FixedEncoderSource final : plant::canopen::EncoderSource {
  std::uint32_t counts = 0;
  std::uint32_t position_counts(std::int64_t) noexcept override { return counts; }
};

struct RigOptions {
  std::array<plant::canopen::EncoderConfig, 3> encoders{};
  std::array<plant::canopen::DriveConfig, 3> drives{};
  std::array<std::int32_t, 3> initial_positions_pu{12'345, -20'000, 300'000};
  MasterConfig master{};
  bool power_on_before_start = false;  ///< nodes already up when the master starts

  RigOptions() {
    for (int i = 0; i < 3; ++i) {
      const auto u = static_cast<unsigned>(i);
      encoders[u].node_id = static_cast<std::uint8_t>(0x11 + i);
      drives[u].node_id = static_cast<std::uint8_t>(1 + i);
    }
  }
};

class Rig {
 public:
  explicit Rig(const RigOptions& options = {}) : options_(options) {
    for (int i = 0; i < 3; ++i) {
      const auto u = static_cast<unsigned>(i);
      sources[u].counts = static_cast<std::uint32_t>(1000 * (i + 1));
      encoders[u] = std::make_unique<plant::canopen::EncoderNode>(options.encoders[u], sources[u]);
      drives[u] = std::make_unique<plant::canopen::DriveNode>(options.drives[u]);
      position_pu[u] = options.initial_positions_pu[u];
      set_feedback(i, position_pu[u], 0, true);
    }
    for (auto& e : encoders) bus.attach(*e);
    for (auto& d : drives) bus.attach(*d);
    bus.before_delivery = [this](const can::TimedFrame& f) {
      if (f.frame.id == 0x080 && physics_enabled) step_physics();
    };
    new_master();
  }

  /// A fresh controller process (the old one, if any, is gone without a word).
  void new_master() {
    master = std::make_unique<CanopenMaster>(options_.master);
    bus.set_master(master.get());
  }
  void kill_master() {
    bus.set_master(nullptr);
    master.reset();
  }

  void power_on_nodes(std::int64_t at_ns) {
    for (std::size_t i = 0; i < 6; ++i) node(i).power_on(at_ns, bus.node_sink(i));
  }
  plant::canopen::SlaveNode& node(std::size_t i) {
    return i < 3 ? static_cast<plant::canopen::SlaveNode&>(*encoders[i]) : *drives[i - 3];
  }

  /// Starts the master at the current time (nodes powered first unless already up).
  void start(bool power_on_first = true) {
    if (power_on_first) power_on_nodes(bus.now());
    bus.measured([&] { ASSERT_TRUE(master->start(bus.now(), bus.master_output())); });
  }

  /// One 10 ms cycle: the bus runs to the next cycle instant, then master.cycle.
  void cycle() {
    t_ns += kCycleNs;
    bus.run_until(t_ns);
    if (master) bus.measured([&] { master->cycle(t_ns, bus.master_output()); });
  }
  void cycles(int n) {
    for (int i = 0; i < n; ++i) cycle();
  }
  /// Runs cycles until the master reaches state (true) or max_cycles pass (false).
  bool run_until(MasterState state, int max_cycles = 500) {
    for (int i = 0; i < max_cycles; ++i) {
      if (master->state() == state) return true;
      cycle();
    }
    return master->state() == state;
  }
  template <typename Pred>
  bool run_until(Pred pred, int max_cycles = 500) {
    for (int i = 0; i < max_cycles; ++i) {
      if (pred()) return true;
      cycle();
    }
    return pred();
  }
  /// Runs the bus without a controller (a dead or restarting master); the plant's physics goes
  /// on every 10 ms without SYNC.
  void idle(std::int64_t duration_ns) {
    const std::int64_t end = t_ns + duration_ns;
    while (t_ns < end) {
      t_ns += kCycleNs;
      bus.run_until(t_ns);
      if (physics_enabled) step_physics();
    }
  }

  void startup_and_enable() {
    start();
    ASSERT_TRUE(run_until(MasterState::kOperational)) << master->startup_failure().message();
    bus.measured([&] { ASSERT_TRUE(master->enable_drives(t_ns)); });
    ASSERT_TRUE(run_until([&] { return master->all_drives_enabled(); }, 100));
  }

  /// The drives' physics: perfect tracking of the latched target one SYNC later (plus a creep a
  /// test may set, a joint that does not stop); a quick stop or fault reaction decelerates for
  /// kStopCycles SYNCs before standstill; at rest with the power stage off.
  static constexpr int kStopCycles = 3;
  void step_physics() {
    for (int i = 0; i < 3; ++i) {
      const auto u = static_cast<unsigned>(i);
      const plant::canopen::DriveDemand& d = drives[u]->demand();
      const std::int32_t before = position_pu[u];
      bool still = true;
      std::int32_t velocity = 0;
      if (d.power_stage_enabled && d.quick_stop_active) {
        ++stopping_cycles[u];
        still = stopping_cycles[u] >= kStopCycles;
        velocity = still ? 0 : 1000 * (kStopCycles - stopping_cycles[u]);
      } else {
        stopping_cycles[u] = 0;
        if (d.power_stage_enabled && !d.halt) position_pu[u] = d.csp_target_pu + creep_pu[u];
        if (d.power_stage_enabled && creep_pu[u] != 0) creep_pu[u] += creep_step_pu[u];
        velocity = static_cast<std::int32_t>((static_cast<std::int64_t>(position_pu[u]) - before) *
                                             1'000'000'000 / kCycleNs);
        still = velocity == 0;
      }
      set_feedback(i, position_pu[u], velocity, still);
    }
  }
  void set_feedback(int leg, std::int32_t position, std::int32_t velocity, bool standstill) {
    plant::canopen::DriveFeedback f = drives[static_cast<unsigned>(leg)]->feedback();
    f.position_actual_pu = position;
    f.velocity_actual_pu_s = velocity;
    f.following_error_pu = 0;
    f.standstill = standstill;
    drives[static_cast<unsigned>(leg)]->set_feedback(f);
  }

  /// Frames logged with this id since index `from`.
  std::vector<InProcessBus::Logged> frames_with_id(std::uint32_t id, std::size_t from = 0) const {
    std::vector<InProcessBus::Logged> v;
    for (std::size_t i = from; i < bus.log.size(); ++i) {
      if (bus.log[i].frame.frame.id == id) v.push_back(bus.log[i]);
    }
    return v;
  }
  /// The events still in the master's log, of one kind (and node, if not 0).
  int count_events(EventKind kind, std::uint8_t node = 0) const {
    int n = 0;
    const EventLog& log = master->events();
    for (std::size_t i = 0; i < log.size(); ++i) {
      if (log[i].kind == kind && (node == 0 || log[i].node == node)) ++n;
    }
    return n;
  }
  const Event* find_event(EventKind kind, std::uint8_t node = 0) const {
    const EventLog& log = master->events();
    for (std::size_t i = 0; i < log.size(); ++i) {
      if (log[i].kind == kind && (node == 0 || log[i].node == node)) return &log[i];
    }
    return nullptr;
  }
  std::string dump_events() const {
    std::string s;
    std::array<char, 160> buf{};
    const EventLog& log = master->events();
    for (std::size_t i = 0; i < log.size(); ++i) {
      s += std::string(format_event(log[i], master->nodes().label_of(log[i].node), buf));
      s += '\n';
    }
    return s;
  }

  RigOptions options_;
  std::array<FixedEncoderSource, 3> sources{};
  std::array<std::unique_ptr<plant::canopen::EncoderNode>, 3> encoders;
  std::array<std::unique_ptr<plant::canopen::DriveNode>, 3> drives;
  std::array<std::int32_t, 3> position_pu{};
  std::array<int, 3> stopping_cycles{};
  std::array<std::int32_t, 3> creep_pu{};  ///< offset from the target (grows by the step)
  std::array<std::int32_t, 3> creep_step_pu{};
  bool physics_enabled = true;
  InProcessBus bus;
  std::unique_ptr<CanopenMaster> master;
  std::int64_t t_ns = 0;
};

}  // namespace zenith::ctl::canopen::testing
