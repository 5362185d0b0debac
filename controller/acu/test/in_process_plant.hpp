// The ACU core against the REAL plant, in one process and in virtual time: the plant core
// (plant/core/plant_core.hpp, as zenith-plant runs it, here without truth and with the faults
// the tests inject directly), and a link that carries frames between the ACU core and the plant
// with a fixed latency. Deterministic: no threads, no bus, no clock.
//
// Time: frames the ACU sends at t reach the plant at t + kLinkDelayNs; frames a node emits for
// instant d reach the ACU at d + kLinkDelayNs, stamped with that instant. The plant's deadlines
// and the frames for it are handed to the plant core in time order.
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
#include "plant/canopen/frame_sink.hpp"
#include "plant/core/plant_core.hpp"
#include "plant/core/plant_setup.hpp"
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
      : core_(core), plant_out_(*this), plant_(setup, plant_out_, nullptr), core_out_(*this) {
    plant_.start(now_ns_);
  }

  // The plant's and the core's outputs point into this object.
  InProcessPlant(const InProcessPlant&) = delete;
  InProcessPlant& operator=(const InProcessPlant&) = delete;

  // ---- the plant ------------------------------------------------------------------------------

  /// Boot-up of every node at now() (the plant process starting).
  void power_on() {
    plant_.start(now_ns_);
    plant_.power_on();
  }

  plant::canopen::DriveNode& drive(int leg) { return plant_.drive(leg); }
  plant::canopen::EncoderNode& encoder(int leg) { return plant_.encoder(leg); }
  plant::PlantModel& model() { return plant_.model(); }
  /// True boresight, mount (= plant base) frame.
  Vec3 true_boresight() const { return plant_.model().physics().truth().boresight.direction_base; }
  /// The CSP target a drive latched last, joint rad.
  double latched_target_rad(int leg) {
    return can::drive_pu_to_rad(plant_.scaling(), drive(leg).demand().csp_target_pu);
  }

  /// An encoder dropout as the plant core applies FaultKind::kDropout: TPDOs muted, timers run.
  void set_encoder_dropout(int leg, bool on) { encoder(leg).set_pdo_silent(on); }
  /// A drive fault as the plant core applies FaultKind::kDriveFault, at now(): EMCY, fault
  /// reaction, fault (latched in the drive until the master resets it).
  void inject_drive_fault(int leg, std::uint16_t error_code) {
    plant_.inject_drive_fault(leg, error_code, now_ns_);
  }
  /// Frames lost to a full node sink (a harness bug).
  long sink_overflow() const { return static_cast<long>(plant_.stats().sink_overflows); }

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
  std::uint64_t cycles_run = 0;

 private:
  static constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();
  static constexpr std::size_t kQueueCapacity = 256;

  // What the plant's nodes emit goes on the link at its due instant (or now).
  struct PlantOut final : plant::PlantFrameOutput {
    explicit PlantOut(InProcessPlant& p) : plant(p) {}
    void send(const plant::canopen::EmittedFrame& e) noexcept override {
      const std::int64_t due =
          e.due_ns == plant::canopen::ArrayFrameSink<64>::kNoDueTime ? plant.now_ns_ : e.due_ns;
      (void)plant.enqueue(e.frame, due + kLinkDelayNs, /*to_plant=*/false);
    }
    InProcessPlant& plant;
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

  /// Node deadlines and frame arrivals up to and including t_end, in time order; stops early
  /// after a frame to the core once stop() holds.
  template <typename Stop>
  void run_until(std::int64_t t_end, Stop&& stop) {
    for (;;) {
      const std::size_t k = earliest();
      const std::int64_t arrival = k < queued_ ? queue_[k].arrive_ns : kNever;
      const std::int64_t deadline = plant_.next_deadline_ns();
      const std::int64_t next = std::min(arrival, deadline);
      if (next > t_end) return;
      if (next > now_ns_) now_ns_ = next;
      if (deadline < arrival) {
        plant_.on_deadline(deadline);
        continue;
      }
      const InFlight f = queue_[k];
      queue_[k] = queue_[--queued_];
      const can::TimedFrame timed{f.frame, f.arrive_ns};
      if (f.to_plant) {
        plant_.on_frame(timed);
      } else {
        measured([&] { core_.on_frame(timed, core_out_); });
        if (stop()) return;
      }
    }
  }

  AcuCore& core_;
  PlantOut plant_out_;
  plant::PlantCore plant_;
  CoreOut core_out_;
  std::array<InFlight, kQueueCapacity> queue_{};
  std::size_t queued_ = 0;
  std::uint64_t next_seq_ = 0;
  std::int64_t now_ns_ = kEpochNs;
  std::int64_t sync_ns_ = kEpochNs;
};

}  // namespace zenith::ctl::testing
