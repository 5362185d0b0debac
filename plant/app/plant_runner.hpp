// The plant emulator's process loop: the plant core (plant/core/plant_core.hpp) on a bus, its
// truth on DDS, bus faults handed to the built-in bus, and the stop signal.
//
// All waiting goes through the bus (receive with a deadline), so the same loop runs in real time
// and in the built-in bus's virtual time. The plant wakes only for bus events (SYNC, NMT, SDO
// requests and its own encoders' timers) and the core's deadlines, not once per physics step.
#pragma once

#include <cstdint>
#include <memory>

#include "can_frames/bus/bus.hpp"
#include "plant/core/plant_core.hpp"
#include "plant/core/plant_setup.hpp"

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
  std::uint64_t send_failures = 0;  ///< bus refused a frame (counted, never silent)
  std::uint64_t wakeups = 0;
  PlantCoreStats core;  ///< truth_dropped: refused by a full DDS ring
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

  PlantRunStats stats() const noexcept;
  const PlantModel& model() const noexcept { return core_.model(); }
  std::int64_t start_ns() const noexcept { return core_.start_ns(); }
  const canopen::DriveNode& drive(int leg) const noexcept { return core_.drive(leg); }
  const canopen::EncoderNode& encoder(int leg) const noexcept { return core_.encoder(leg); }

 private:
  class BusOutput;
  class DdsTruth;

  void install_bus_faults();
  void poll_fault_commands(std::int64_t now_ns);
  std::int64_t next_deadline() const noexcept;

  can::Bus& bus_;
  TruthPublisher* truth_;
  can::sim::SimBusControl* bus_control_;
  PlantRunStats stats_;  ///< the bus's side; the core's counts are merged in stats()
  std::unique_ptr<BusOutput> output_;
  std::unique_ptr<DdsTruth> dds_truth_;
  PlantCore core_;
  std::int64_t next_command_poll_ns_ = 0;
};

}  // namespace zenith::plant
