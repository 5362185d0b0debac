// The plant emulator's loop: six CANopen slaves wired to the plant model, on a bus, with the
// fault timeline and the ground-truth output.
//
// All waiting goes through the bus (receive with a deadline), so the same loop runs in real time
// and in the built-in bus's virtual time. The physics is stepped lazily: whenever a frame or a
// node deadline comes due, the model first advances to that instant (1 ms steps), publishing
// truth at every truth instant on the way. The plant therefore wakes only for bus events (SYNC,
// NMT, SDO requests and its own encoders' timers), not once per physics step. On a SYNC the
// drives' feedback is taken from the physics first, then the nodes answer, then their new
// demands go to the physics.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "can_frames/bus/bus.hpp"
#include "plant/app/plant_setup.hpp"
#include "plant/canopen/drive_node.hpp"
#include "plant/canopen/encoder_node.hpp"
#include "plant/canopen/frame_sink.hpp"
#include "plant/faults/fault_timeline.hpp"
#include "plant/physics/plant_model.hpp"

namespace zenith::can::sim {
class SimBusControl;
}

namespace zenith::plant {

class TruthPublisher;

enum class RunEnd : std::uint8_t {
  kStopRequested,  ///< SIGTERM / SIGINT
  kBusClosed,      ///< the bus went away (the bench shut the daemon down)
  kEndTime,        ///< reached the requested end time
  kBusError,       ///< the bus failed
};
const char* to_string(RunEnd end) noexcept;

struct PlantRunStats {
  std::uint64_t frames_received = 0;
  std::uint64_t frames_sent = 0;
  std::uint64_t send_failures = 0;   ///< bus refused a frame (counted, never silent)
  std::uint64_t sink_overflows = 0;  ///< frames the nodes emitted beyond the sink's capacity
  std::uint64_t wakeups = 0;
  std::uint64_t physics_steps = 0;
  std::uint64_t truth_samples = 0;
  std::uint64_t truth_dropped = 0;  ///< truth or event refused by a full DDS ring
  std::uint64_t fault_transitions = 0;
};

class PlantRunner {
 public:
  /// `truth` and `bus_control` may be null (no DDS; no bus faults: then the setup must not hold
  /// any). Throws std::invalid_argument for a setup the models reject.
  PlantRunner(const PlantSetup& setup, can::Bus& bus, TruthPublisher* truth,
              can::sim::SimBusControl* bus_control);
  ~PlantRunner();

  /// Powers the nodes on (boot-up messages) at the bus clock's now and runs until a stop
  /// request, the bus closing, or end_ns (relative to the start; kNever: no end).
  RunEnd run(std::int64_t end_after_ns = kNever);

  const PlantRunStats& stats() const noexcept { return stats_; }
  const PlantModel& model() const noexcept { return *model_; }
  std::int64_t start_ns() const noexcept { return t0_ns_; }
  const canopen::DriveNode& drive(int leg) const noexcept { return *drives_[leg]; }
  const canopen::EncoderNode& encoder(int leg) const noexcept { return *encoders_[leg]; }

 private:
  class EncoderAdapter;

  void power_on(std::int64_t now_ns);
  void handle_frame(const can::TimedFrame& frame);
  void handle_deadline(std::int64_t now_ns);
  void advance_model(std::int64_t t_ns);
  void feedback_to_nodes();
  void demands_to_physics();
  void apply_due_faults(std::int64_t now_ns);
  void apply_fault(const FaultTransition& transition);
  void install_bus_faults();
  void poll_fault_commands(std::int64_t now_ns);
  void publish_truth();
  void publish_model_events();
  void event(std::int64_t t_ns, const char* kind, const std::string& target, const char* fault,
             const std::string& detail, double value);
  void send_emitted();
  std::int64_t next_deadline() const noexcept;

  PlantSetup setup_;
  can::Bus& bus_;
  TruthPublisher* truth_;
  can::sim::SimBusControl* bus_control_;
  std::unique_ptr<PlantModel> model_;
  std::array<std::unique_ptr<EncoderAdapter>, 3> sources_;
  std::array<std::unique_ptr<canopen::EncoderNode>, 3> encoders_;
  std::array<std::unique_ptr<canopen::DriveNode>, 3> drives_;
  canopen::ArrayFrameSink<64> sink_;
  FaultTimeline faults_;
  std::int64_t t0_ns_ = 0;
  std::int64_t truth_period_ns_ = 10'000'000;
  std::int64_t next_truth_ns_ = 0;
  std::int64_t next_command_poll_ns_ = 0;
  std::array<std::uint32_t, 3> encoder_frames_{};
  PlantRunStats stats_;
};

}  // namespace zenith::plant
