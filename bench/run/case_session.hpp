// One case's processes and instruments: the bus (a private zenith-canbus, or a SocketCAN
// interface), zenith-plant and the controller under test as children, the bench's DDS readers
// and its command writer, and a bus participant of its own that records every frame.
//
// Virtual time: the bench is a participant of the built-in bus and holds the clock while it
// commands, so a run is the same however slow the machine. Real time: frames are recorded by a
// thread, and case time is the bus clock (CLOCK_MONOTONIC) less the instant the session began.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "acu.h"
#include "bench/cases/test_case.hpp"
#include "bench/run/bus_flood.hpp"
#include "bench/run/case_commands.hpp"
#include "bench/run/case_metrics.hpp"
#include "bench/run/child_process.hpp"
#include "bench/run/command_sender.hpp"
#include "bench/run/load_processes.hpp"
#include "bench/run/process_memory.hpp"
#include "bench/run/progress_line.hpp"
#include "bench/run/sample_stream.hpp"
#include "bench/run/station_client.hpp"
#include "can_frames/bus/bus.hpp"
#include "can_frames/sim/daemon_process.hpp"
#include "can_frames/sim/sim_bus.hpp"
#include "plant_truth.h"
#include "tools/dds/entity.hpp"
#include "tools/dds/participant.hpp"

namespace zenith::bench {

struct SessionOptions {
  TimeMode time = TimeMode::kVirtual;
  std::string bus;  ///< "sim" (a private zenith-canbus) or "socketcan:IFACE"
  std::string controller_path, plant_path, canbus_path, rotctld_path;
  std::filesystem::path dir;  ///< the case's run folder, holding plant.yaml (and acu.yaml)
  int dds_domain = 0;
  bool acu_config = false;                    ///< dir/acu.yaml exists
  std::int64_t truth_period_ns = 10'000'000;  ///< the plant's (a decimated record's truth gaps)
};

/// A child the bench did not end has ended: the run is no test of the case.
struct ChildEnded : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class CaseSession {
 public:
  /// Starts everything; the controller has joined when it returns. Throws std::runtime_error
  /// with the reason (and the stderr file to read) when something does not come up.
  CaseSession(const TestCase& test_case, const SessionOptions& options);
  ~CaseSession();
  CaseSession(const CaseSession&) = delete;
  CaseSession& operator=(const CaseSession&) = delete;

  /// Case time, ns.
  std::int64_t now();
  /// Lets case time run to t_ns (recording frames). Throws Interrupted when interrupted,
  /// ChildEnded when a child ended (checked at least every kRecordChunkNs in virtual time),
  /// std::runtime_error when the bus ends.
  void run_until(std::int64_t t_ns);
  /// Sends a command (at_ns in case time) and waits for its acknowledgement (the clock is held
  /// meanwhile in virtual time). A refusal is recorded (Collected::refused_commands, a note);
  /// throws when it is not acknowledged.
  void send(const Command& command);
  /// Bus fault rules of the case's bus faults (the built-in bus only).
  void add_bus_faults(const std::vector<Fault>& faults);
  /// The station on zenith-rotctld (a case with `rotctld: {station: ...}`), now (the clock held
  /// until the answer): `P az el`; `p`; the probes (lines the protocol refuses, a client that
  /// vanishes mid-line). Recorded in Collected::station; throws when rotctld does not answer.
  void station_set_pos(double az_deg, double el_deg);
  void station_get_pos();
  void station_probes();
  /// SIGKILL to the controller; returns once the bus has seen it go.
  void crash_controller();
  /// Starts the controller (again) and waits until it has joined the bus.
  void start_controller();
  /// Collects the DDS data up to now, in case time, and ends the load. Once: the samples move
  /// into the result. The session stays usable (time can run on, and it shuts down as usual).
  /// `complete_run`: the case ran to its end, so the samples still in flight are waited for
  /// (and the processes' memory taken); false (interrupted, a child ended): what has arrived.
  Collected& finish(bool complete_run = true);
  /// What ended of the children the bench did not end, in words ("" when none did): the
  /// plant, the bus's daemon, or the controller other than by the case's own crash fault.
  /// Names the process, how it ended, when the record last heard of it, and its last stderr
  /// lines.
  std::string ended_children(const char* when);
  /// The end, begun: the load and the station stopped, the controller told to stop and, in
  /// virtual time, its shutdown run on the clock until it has left the bus, then the plant told
  /// to stop. What is left (the processes' exits, their DDS goodbyes) is the destructor's. Once;
  /// the destructor calls it when nobody did. Alone on the CPUs the controller's 70 ms of
  /// virtual shutdown take about 1 ms; beside the record's writing and judging, 7-30 ms.
  void begin_shutdown();
  /// What happened that the metrics do not show: placement applied or refused, load started.
  const std::vector<std::string>& notes() const { return notes_; }
  /// The controller's process id (0 before it is started).
  pid_t controller_pid() const { return acu_ ? acu_->pid() : 0; }
  /// The controller is meant to be running now: not down after a crash of the fault timeline.
  bool controller_meant_up() const { return !acu_killed_; }
  /// Each process's memory when the case began, once warm and at the end (finish()), by name:
  /// "controller" (its last run), "plant", "bus" (the built-in bus's daemon), "bench".
  const std::vector<std::pair<std::string, MemoryTrace>>& memory() const { return memory_; }

 private:
  // A process's memory is taken once warm after this much case time (or a tenth of a shorter
  // case): start-up has touched its buffers by then.
  static constexpr std::int64_t kMemoryWarmNs = 60'000'000'000;
  void spawn_plant();
  void wait_for_plant();
  // The controller's process, then its start seen through (start_controller does both).
  void spawn_controller();
  void finish_controller_start();
  void wait_for_controller();
  /// Virtual time: the daemon still lists the controller among its clients.
  bool controller_on_bus();
  /// zenith-rotctld beside the controller (a case with `rotctld:`), and the station's client.
  void start_rotctld();
  /// One exchange of the station, recorded; rotctld's stderr named when it fails.
  std::string station_exchange(StationExchange x, int lines = 1);
  /// A real-time case with a bus load: a flooding node tops the bus up to it, from the bits
  /// the recorder counts.
  bool floods_bus() const noexcept { return !virtual_ && case_.load.bus_load > 0; }
  void capture_loop(const std::stop_token& stop);
  void dds_take_loop(const std::stop_token& stop);
  /// Appends what the truth and telemetry readers hold (under dds_mutex_).
  void take_dds();
  /// Virtual time: waits (wall time, at most 2 s) until the bench has the telemetry of the cycle
  /// before now, so that what comes after does not race the controller's DDS writer.
  void wait_for_last_cycle_telemetry();
  /// Throws ChildEnded with ended_children's words when a child ended.
  void throw_if_exited(const char* what);
  /// Once warm (kMemoryWarmNs of case time, or a tenth of a shorter case): sample_memory(1).
  void warm_memory();
  /// Each process's memory now, as the start (0), warm (1) or end (2) of its MemoryTrace.
  void sample_memory(int instant);
  /// Room for the whole record up front (what the case's record keeps), and its streams.
  void reserve_record();
  void place(const char* who, pid_t pid, const std::optional<ProcessPlacement>& placement);
  std::int64_t bus_now();

  const TestCase& case_;
  SessionOptions options_;
  ProgressLine progress_;  ///< how far a long case has come, on the console
  bool virtual_;
  dds::Participant participant_;
  std::unique_ptr<can::sim::DaemonProcess> daemon_;
  std::unique_ptr<can::sim::SimBusControl> control_;
  std::string bus_uri_;
  CommandSender commands_;
  dds::Reader<zenith_acu_AcuTelemetry> telemetry_;
  dds::Reader<zenith_plant_PlantTruth> truth_;
  // The controller and the plant wait for readers of all their topics before they join.
  dds::Reader<zenith_acu_AcuStatus> status_;
  dds::Reader<zenith_plant_PlantEvent> events_;
  std::unique_ptr<can::Bus> keeper_;
  std::int64_t left_bus_at_ns_ = 0;  ///< the bus clock when the recorder left the bus
  std::unique_ptr<ChildProcess> plant_, acu_, rotctld_;
  int rotctld_port_ = 0;
  std::unique_ptr<StationClient> station_;
  std::int64_t t0_ns_ = 0;  ///< bus time of case time 0
  int acu_starts_ = 0;
  bool acu_killed_ = false;     ///< down after a crash fault, until it restarts
  bool shutting_down_ = false;  ///< in the destructor: the children's ends are the bench's
  bool shutdown_begun_ = false;
  bool memory_warm_ = false;
  std::int64_t controller_warm_at_ns_ = -1;  ///< a restarted controller's warm sample, case time
  std::vector<std::pair<std::string, MemoryTrace>> memory_;
  // Real time: what the recording thread saw.
  std::atomic<int> heartbeats_{0};
  std::atomic<std::int64_t> bus_bits_{0};
  std::unique_ptr<LoadProcesses> load_;
  std::unique_ptr<BusFlood> flood_;
  std::vector<std::string> notes_;
  std::mutex frames_mutex_;
  std::mutex dds_mutex_;
  std::vector<zenith_acu_AcuTelemetry> telemetry_raw_;
  std::int64_t newest_telemetry_ns_ = -1;  ///< the newest telemetry sample read (bus time)
  std::vector<zenith_plant_PlantTruth> truth_raw_;
  // A decimated record (record.every_s): the streams, and what a take reads before them.
  std::optional<RecordStreams> streams_;
  std::vector<zenith_acu_AcuTelemetry> telemetry_read_;
  std::vector<zenith_plant_PlantTruth> truth_read_;
  Collected data_;
  // Last, so that they stop (jthread: stop, then join) before what they use goes, also when the
  // constructor throws. Real time: the recording thread. Virtual time: a thread that takes truth
  // and telemetry while the run goes (kVirtualDdsTakePeriod).
  std::jthread capture_;
  std::jthread dds_taker_;
};

}  // namespace zenith::bench
