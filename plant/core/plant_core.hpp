// The plant's pure part: six CANopen slaves wired to the plant model (and a seventh, the tracking
// receiver, wired to the RF model when the setup has one), with the fault timeline and the
// ground truth. Frames and time go in, frames and truth come out; no bus, no DDS, no clock.
// zenith-plant (plant/app) runs it over a bus; the controller's in-process tests and tuning
// tools run it over a simulated link (controller/acu/test/in_process_plant.hpp).
//
// The physics is stepped lazily: before a frame or a deadline is handled, the model advances to
// that instant (1 ms steps), giving truth at every truth instant on the way. On a frame or a
// deadline the drives' feedback is taken from the physics first, then the nodes act, then their
// new demands go to the physics (so on a SYNC: feedback, then the TPDOs, then the demands).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "can_frames/bus/can_frame.hpp"
#include "can_frames/frames/scaling.hpp"
#include "plant/canopen/drive_node.hpp"
#include "plant/canopen/encoder_node.hpp"
#include "plant/canopen/frame_sink.hpp"
#include "plant/canopen/receiver_node.hpp"
#include "plant/core/plant_outputs.hpp"
#include "plant/core/plant_setup.hpp"
#include "plant/faults/fault_timeline.hpp"
#include "plant/physics/plant_model.hpp"
#include "plant/rf/receiver_model.hpp"

namespace zenith::plant {

struct PlantCoreStats {
  std::uint64_t sink_overflows = 0;  ///< frames the nodes emitted beyond the sink's capacity
  std::uint64_t physics_steps = 0;
  std::uint64_t truth_samples = 0;
  std::uint64_t truth_dropped = 0;  ///< truth or event the truth output refused
  std::uint64_t fault_transitions = 0;
};

class PlantCore {
 public:
  /// `truth` may be null (no truth, no events). Throws std::invalid_argument for a setup the
  /// models reject. `frames` and `truth` must outlive the core.
  PlantCore(const PlantSetup& setup, PlantFrameOutput& frames, TruthOutput* truth);
  ~PlantCore();
  PlantCore(const PlantCore&) = delete;
  PlantCore& operator=(const PlantCore&) = delete;

  /// The plant's start on the caller's clock: fault times become absolute from here. Then
  /// power_on(); in between, faults() holds the absolute timeline (for the bus's own rules).
  void start(std::int64_t now_ns);
  /// First truth sample and every node's boot-up, at the start instant.
  void power_on();

  /// A frame on the bus, at its timestamp.
  void on_frame(const can::TimedFrame& frame);
  /// A deadline (next_deadline_ns() or any instant after the last event) has come.
  void on_deadline(std::int64_t now_ns);
  /// The physics (and truth) up to t_ns, nothing else: the end of a run.
  void advance_to(std::int64_t t_ns);
  /// The next fault transition or node deadline; kNever when there is none.
  std::int64_t next_deadline_ns() const noexcept;
  /// The model's time on the caller's clock (its last event).
  std::int64_t model_time_ns() const noexcept { return t0_ns_ + model_->physics().time_ns(); }

  /// A fault commanded at run time; a bad one (or a bus fault) is reported as an event.
  void command_fault(const FaultCommandSample& command, std::int64_t now_ns);
  /// A drive fault at now_ns outside the timeline: EMCY, fault reaction, fault (latched).
  void inject_drive_fault(int leg, std::uint16_t error_code, std::int64_t now_ns);

  const PlantCoreStats& stats() const noexcept { return stats_; }
  const PlantSetup& setup() const noexcept { return setup_; }
  const FaultTimeline& faults() const noexcept { return faults_; }
  PlantModel& model() noexcept { return *model_; }
  const PlantModel& model() const noexcept { return *model_; }
  std::int64_t start_ns() const noexcept { return t0_ns_; }
  const can::DriveScaling& scaling() const noexcept { return scaling_; }
  /// PDOs each encoder emitted (sent or not), for the truth.
  const std::array<std::uint32_t, 3>& encoder_frames() const noexcept { return encoder_frames_; }
  canopen::DriveNode& drive(int leg) noexcept { return *drives_[static_cast<std::size_t>(leg)]; }
  const canopen::DriveNode& drive(int leg) const noexcept {
    return *drives_[static_cast<std::size_t>(leg)];
  }
  canopen::EncoderNode& encoder(int leg) noexcept {
    return *encoders_[static_cast<std::size_t>(leg)];
  }
  const canopen::EncoderNode& encoder(int leg) const noexcept {
    return *encoders_[static_cast<std::size_t>(leg)];
  }
  /// The tracking receiver and its RF model; null without `rf` in the setup.
  const canopen::ReceiverNode* receiver() const noexcept { return receiver_.get(); }
  const rf::ReceiverModel* receiver_model() const noexcept { return rx_model_.get(); }

 private:
  class EncoderAdapter;
  class ReceiverAdapter;

  void advance_model(std::int64_t t_ns);
  void update_receiver_model();
  void feedback_to_nodes();
  void demands_to_physics();
  void apply_due_faults(std::int64_t now_ns);
  void apply_fault(const FaultTransition& transition);
  void apply_receiver_fault(const FaultSpec& fault, bool on, std::int64_t t_ns);
  void publish_truth();
  void publish_model_events();
  void event(std::int64_t t_ns, const char* kind, const std::string& target, const char* fault,
             const std::string& detail, double value);
  void flush();

  PlantSetup setup_;
  PlantFrameOutput& frames_;
  TruthOutput* truth_;
  std::unique_ptr<PlantModel> model_;
  can::DriveScaling scaling_;
  std::array<std::unique_ptr<EncoderAdapter>, 3> sources_;
  std::array<std::unique_ptr<canopen::EncoderNode>, 3> encoders_;
  std::array<std::unique_ptr<canopen::DriveNode>, 3> drives_;
  std::unique_ptr<rf::ReceiverModel> rx_model_;
  std::unique_ptr<ReceiverAdapter> rx_source_;
  std::unique_ptr<canopen::ReceiverNode> receiver_;
  canopen::ArrayFrameSink<64> sink_;
  FaultTimeline faults_;
  std::int64_t t0_ns_ = 0;
  std::int64_t truth_period_ns_ = 10'000'000;
  std::int64_t next_truth_ns_ = 0;
  std::array<std::uint32_t, 3> encoder_frames_{};
  PlantCoreStats stats_;
};

}  // namespace zenith::plant
