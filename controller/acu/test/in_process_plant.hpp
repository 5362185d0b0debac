// The ACU core against the REAL plant, in one process and in virtual time: the plant's three
// EncoderNodes and three DriveNodes wired to its physics as plant/app/plant_runner.cpp wires
// them (simplified: no truth, no fault timeline, no DDS), and a link that carries frames between
// the core and the plant with a fixed latency. Deterministic: no threads, no bus, no clock.
//
// Time: frames the core sends at t reach the plant at t + kLinkDelayNs; frames a node emits for
// instant d reach the core at d + kLinkDelayNs, stamped with that instant. The plant handles its
// node deadlines and the frames for it in time order; before each it advances the physics to
// that instant, hands the drives their feedback, lets the nodes act, then passes the drives'
// demands to the physics (so on a SYNC: feedback first, then the TPDOs, then the demands).
//
// cycle() runs one 10 ms cycle the way controller/acu/acu_loop.cpp does: everything up to the
// SYNC instant, begin_cycle, frames until inputs_complete() or the input window ends, the
// command due (if any), end_cycle. The link's queue and the nodes' sink are fixed arrays, so the
// harness allocates nothing after construction; every call into the core is also counted on its
// own (core_allocations).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>

#include "can_frames/bus/can_frame.hpp"
#include "can_frames/frames/scaling.hpp"
#include "controller/acu/acu_core.hpp"
#include "controller/canopen/frame_output.hpp"
#include "plant/app/plant_setup.hpp"
#include "plant/canopen/drive_node.hpp"
#include "plant/canopen/encoder_node.hpp"
#include "plant/canopen/frame_sink.hpp"
#include "plant/physics/plant_model.hpp"
#include "tools/testing/allocation_counter.hpp"

namespace zenith::ctl::testing {

inline constexpr std::int64_t kUs = 1'000;
inline constexpr std::int64_t kMs = 1'000'000;
inline constexpr std::int64_t kSec = 1'000'000'000;
inline constexpr std::int64_t kLinkDelayNs = 130 * kUs;
/// A non-zero epoch, like a real bus clock (0 is a sentinel in places).
inline constexpr std::int64_t kEpochNs = 5 * kSec;

class InProcessPlant {
 public:
  InProcessPlant(const plant::PlantSetup& setup, AcuCore& core)
      : core_(core),
        model_(std::make_unique<plant::PlantModel>(setup.params, setup.geometry)),
        scaling_{setup.canopen.drive_pu_per_rev},
        core_out_(*this) {
    for (int leg = 0; leg < 3; ++leg) {
      const auto i = static_cast<std::size_t>(leg);
      plant::UpperEncoder& sensor = model_->encoder(leg);
      sources_[i] = std::make_unique<EncoderAdapter>(sensor, t0_ns_);

      plant::canopen::EncoderConfig ec;
      ec.node_id = setup.nodes.encoder_nodes[i];
      ec.identity.serial_number = 0x1000u + static_cast<std::uint32_t>(leg);
      ec.heartbeat_ms = setup.canopen.heartbeat_ms;
      ec.clock_drift_ppm = sensor.params().clock_drift_ppm;
      ec.physical_counts_per_rev = sensor.counts_per_rev();
      ec.counts_per_rev = sensor.counts_per_rev();
      ec.cyclic_timer_ms = setup.canopen.encoder_cyclic_timer_ms;
      ec.transmission_type = setup.canopen.encoder_transmission_type;
      encoders_[i] = std::make_unique<plant::canopen::EncoderNode>(ec, *sources_[i]);

      plant::canopen::DriveConfig dc;
      dc.node_id = setup.nodes.drive_nodes[i];
      dc.identity.serial_number = 0x2000u + static_cast<std::uint32_t>(leg);
      dc.heartbeat_ms = setup.canopen.heartbeat_ms;
      dc.following_error_window_pu = setup.canopen.following_error_window_pu;
      dc.following_error_timeout_ms = setup.canopen.following_error_timeout_ms;
      dc.rpdo_timeout_ms = setup.canopen.rpdo_timeout_ms;
      drives_[i] = std::make_unique<plant::canopen::DriveNode>(dc);
    }
  }

  // The encoder adapters and the core's output point into this object.
  InProcessPlant(const InProcessPlant&) = delete;
  InProcessPlant& operator=(const InProcessPlant&) = delete;

  // ---- the plant ------------------------------------------------------------------------------

  /// Boot-up of every node at now() (the plant process starting).
  void power_on() {
    t0_ns_ = now_ns_;
    for (auto& node : drives_) node->power_on(now_ns_, sink_);
    for (auto& node : encoders_) node->power_on(now_ns_, sink_);
    flush_sink();
  }

  plant::canopen::DriveNode& drive(int leg) { return *drives_[static_cast<std::size_t>(leg)]; }
  plant::canopen::EncoderNode& encoder(int leg) {
    return *encoders_[static_cast<std::size_t>(leg)];
  }
  plant::PlantModel& model() { return *model_; }
  /// True boresight, mount (= plant base) frame.
  Vec3 true_boresight() const { return model_->physics().truth().boresight.direction_base; }
  /// The CSP target a drive latched last, joint rad.
  double latched_target_rad(int leg) {
    return can::drive_pu_to_rad(scaling_, drive(leg).demand().csp_target_pu);
  }

  /// An encoder dropout as plant_runner applies FaultKind::kDropout: TPDOs muted, timers run.
  void set_encoder_dropout(int leg, bool on) { encoder(leg).set_pdo_silent(on); }
  /// A drive fault as plant_runner applies FaultKind::kDriveFault, at now(): EMCY, fault
  /// reaction, fault (latched in the drive until the master resets it).
  void inject_drive_fault(int leg, std::uint16_t error_code) {
    advance_model(now_ns_);
    feedback_to_nodes();
    drive(leg).inject_fault(error_code, now_ns_, sink_);
    demands_to_physics();
    flush_sink();
  }

  // ---- the core's side ------------------------------------------------------------------------

  std::int64_t now() const { return now_ns_; }
  std::int64_t last_sync_ns() const { return sync_ns_; }
  canopen::FrameOutput& core_output() { return core_out_; }

  void start_core() {
    measured([&] { core_.start(now_ns_, core_out_); });
    sync_ns_ = now_ns_;
  }

  /// One cycle; `command` (if any) is executed at the cycle's SYNC time after the inputs, as the
  /// loop does with commands due. Returns its result.
  std::optional<CommandResult> cycle(LoopCommand* command = nullptr) {
    const std::int64_t period = core_.config().loop.cycle_ns;
    sync_ns_ += period;
    while (sync_ns_ < now_ns_)
      sync_ns_ += period;  // deadlines gone by are skipped, as the loop does
    run_until(sync_ns_, [] { return false; });
    now_ns_ = sync_ns_;
    measured([&] { core_.begin_cycle(sync_ns_, core_out_); });
    run_until(sync_ns_ + core_.config().loop.input_window_ns, [&] {
      bool complete = false;
      measured([&] { complete = core_.inputs_complete(); });
      return complete;
    });
    std::optional<CommandResult> result;
    if (command != nullptr) {
      measured([&] { result = core_.execute(*command, core_.sync_ns()); });
    }
    measured([&] { core_.end_cycle(now_ns_, core_out_); });
    ++cycles_run;
    return result;
  }
  void cycles(int n) {
    for (int i = 0; i < n; ++i) cycle();
  }
  /// Cycles until pred() holds after a cycle (true) or max_cycles ran (false).
  template <typename Pred>
  bool run_cycles_until(Pred pred, int max_cycles) {
    for (int i = 0; i < max_cycles; ++i) {
      if (pred()) return true;
      cycle();
    }
    return pred();
  }
  /// Runs the link and the plant (no core calls but frames delivered to it) up to t.
  void idle_until(std::int64_t t_ns) {
    run_until(t_ns, [] { return false; });
    if (t_ns > now_ns_) now_ns_ = t_ns;
  }

  long core_allocations = 0;  ///< heap allocations inside calls into the core
  long link_overflow = 0;     ///< frames lost to a full link queue (a harness bug)
  long sink_overflow = 0;     ///< frames lost to a full node sink (a harness bug)
  std::uint64_t cycles_run = 0;

 private:
  static constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();
  static constexpr std::size_t kQueueCapacity = 256;

  class EncoderAdapter final : public plant::canopen::EncoderSource {
   public:
    EncoderAdapter(plant::UpperEncoder& encoder, const std::int64_t& t0_ns)
        : encoder_(encoder), t0_ns_(t0_ns) {}
    std::uint32_t position_counts(std::int64_t transmit_ns) noexcept override {
      return encoder_.position_counts(transmit_ns - t0_ns_);
    }

   private:
    plant::UpperEncoder& encoder_;
    const std::int64_t& t0_ns_;
  };

  struct CoreOut final : canopen::FrameOutput {
    explicit CoreOut(InProcessPlant& p) : plant(p) {}
    bool send(const can::CanFrame& frame) noexcept override {
      return plant.enqueue(frame, plant.now_ns_ + kLinkDelayNs, /*to_plant=*/true);
    }
    InProcessPlant& plant;
  };

  struct InFlight {
    can::CanFrame frame;
    std::int64_t arrive_ns = 0;
    std::uint64_t seq = 0;  ///< send order, to break ties in time
    bool to_plant = false;
  };

  template <typename F>
  void measured(F&& f) {
    const long before = zenith::testing::allocation_count();
    f();
    core_allocations += zenith::testing::allocation_count() - before;
  }

  bool enqueue(const can::CanFrame& frame, std::int64_t arrive_ns, bool to_plant) noexcept {
    if (queued_ == kQueueCapacity) {
      ++link_overflow;
      return false;
    }
    queue_[queued_++] = InFlight{frame, arrive_ns, next_seq_++, to_plant};
    return true;
  }
  std::size_t earliest() const noexcept {
    std::size_t best = queued_;
    for (std::size_t i = 0; i < queued_; ++i) {
      if (best == queued_ || queue_[i].arrive_ns < queue_[best].arrive_ns ||
          (queue_[i].arrive_ns == queue_[best].arrive_ns && queue_[i].seq < queue_[best].seq)) {
        best = i;
      }
    }
    return best;
  }

  std::int64_t plant_deadline() const noexcept {
    std::int64_t t = kNever;
    for (const auto& node : drives_) t = std::min(t, node->next_deadline_ns());
    for (const auto& node : encoders_) t = std::min(t, node->next_deadline_ns());
    return t;
  }

  /// Node deadlines and frame arrivals up to and including t_end, in time order; stops early
  /// after a frame to the core once stop() holds.
  template <typename Stop>
  void run_until(std::int64_t t_end, Stop&& stop) {
    for (;;) {
      const std::size_t k = earliest();
      const std::int64_t arrival = k < queued_ ? queue_[k].arrive_ns : kNever;
      const std::int64_t deadline = plant_deadline();
      const std::int64_t next = std::min(arrival, deadline);
      if (next > t_end) return;
      if (next > now_ns_) now_ns_ = next;
      if (deadline < arrival) {
        plant_deadline_due(deadline);
        continue;
      }
      const InFlight f = queue_[k];
      queue_[k] = queue_[--queued_];
      const can::TimedFrame timed{f.frame, f.arrive_ns};
      if (f.to_plant) {
        plant_frame(timed);
      } else {
        measured([&] { core_.on_frame(timed, core_out_); });
        if (stop()) return;
      }
    }
  }

  // The plant_runner's handle_deadline / handle_frame, without truth and fault timeline.
  void plant_deadline_due(std::int64_t t_ns) {
    advance_model(t_ns);
    feedback_to_nodes();
    for (auto& node : drives_) node->advance(t_ns, sink_);
    for (auto& node : encoders_) node->advance(t_ns, sink_);
    demands_to_physics();
    flush_sink();
  }
  void plant_frame(const can::TimedFrame& frame) {
    advance_model(frame.t_ns);
    feedback_to_nodes();
    for (auto& node : drives_) node->on_frame(frame, sink_);
    for (auto& node : encoders_) node->on_frame(frame, sink_);
    demands_to_physics();
    flush_sink();
  }
  void advance_model(std::int64_t t_ns) {
    plant::PlantPhysics& physics = model_->physics();
    const std::int64_t target = t_ns - t0_ns_;
    while (physics.time_ns() < target) physics.step();
    plant::PlantEvent e;
    while (physics.pop_event(e)) {
    }
  }
  void feedback_to_nodes() {
    for (int leg = 0; leg < 3; ++leg) {
      const plant::DriveFeedback fb = model_->physics().feedback(leg);
      plant::canopen::DriveFeedback out;
      out.position_actual_pu = can::drive_rad_to_pu(scaling_, fb.position_joint_rad);
      out.velocity_actual_pu_s = can::drive_rad_s_to_pu_s(scaling_, fb.velocity_joint_rad_s);
      out.following_error_pu = can::drive_rad_to_pu(scaling_, fb.following_error_rad);
      out.standstill = fb.standstill;
      out.internal_limit = fb.at_limit;
      drive(leg).set_feedback(out);
    }
  }
  void demands_to_physics() {
    for (int leg = 0; leg < 3; ++leg) {
      const plant::canopen::DriveDemand& d = drive(leg).demand();
      plant::DriveDemand out;
      out.enabled = d.power_stage_enabled;
      out.quick_stop = d.quick_stop_active || d.halt;
      out.target_joint_rad = can::drive_pu_to_rad(scaling_, d.csp_target_pu);
      out.target_sync_ns = d.target_latched_ns - t0_ns_;
      out.target_count = static_cast<std::uint32_t>(d.latched_target_count);
      model_->physics().set_demand(leg, out);
    }
  }
  void flush_sink() {
    sink_overflow += static_cast<long>(sink_.dropped());
    for (const plant::canopen::EmittedFrame& e : sink_) {
      const std::int64_t due =
          e.due_ns == plant::canopen::ArrayFrameSink<64>::kNoDueTime ? now_ns_ : e.due_ns;
      (void)enqueue(e.frame, due + kLinkDelayNs, /*to_plant=*/false);
    }
    sink_.clear();
  }

  AcuCore& core_;
  std::unique_ptr<plant::PlantModel> model_;
  can::DriveScaling scaling_;
  std::array<std::unique_ptr<EncoderAdapter>, 3> sources_;
  std::array<std::unique_ptr<plant::canopen::EncoderNode>, 3> encoders_;
  std::array<std::unique_ptr<plant::canopen::DriveNode>, 3> drives_;
  plant::canopen::ArrayFrameSink<64> sink_;
  CoreOut core_out_;
  std::array<InFlight, kQueueCapacity> queue_{};
  std::size_t queued_ = 0;
  std::uint64_t next_seq_ = 0;
  std::int64_t now_ns_ = kEpochNs;
  std::int64_t t0_ns_ = kEpochNs;
  std::int64_t sync_ns_ = kEpochNs;
};

}  // namespace zenith::ctl::testing
