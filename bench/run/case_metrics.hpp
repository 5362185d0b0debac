// The metrics of a case run (DESIGN.md §7) from what the bench collected: the controller's
// telemetry, the plant's truth and the bus traffic, all in case time (ns from case start), and
// the bench's own target (bench/oracle). Pointing is judged on the sky: the plant's true site
// boresight against the target, at every truth sample; nothing of the controller's enters it.
// Pure functions of the data: bench/run/test/case_metrics_test.cpp feeds them synthetic runs.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "acu.h"
#include "bench/cases/test_case.hpp"
#include "bench/oracle/site_direction.hpp"
#include "bench/oracle/target_oracle.hpp"
#include "bench/run/case_commands.hpp"
#include "bench/run/sample_stream.hpp"
#include "bench/run/station_exchange.hpp"
#include "can_frames/bus/bus.hpp"
#include "can_frames/frames/node_map.hpp"
#include "plant_truth.h"

namespace zenith::bench {

struct Collected {
  std::vector<zenith_acu_AcuTelemetry> telemetry;  ///< every controller run, in order
  std::vector<zenith_plant_PlantTruth> truth;
  std::vector<can::TimedFrame> frames;
  /// Each frame's length on the wire in bits (stuffing included), parallel to `frames` once
  /// count_frame_bits() has run; empty, the metrics count them themselves. Counted once: every
  /// window's bus load needs them, and a 70 s pass has about 95 000 frames.
  std::vector<std::uint8_t> frame_bits;
  std::vector<Command> commands;          ///< the commands the controller accepted (case time)
  std::vector<Command> refused_commands;  ///< those it refused
  std::vector<std::int64_t> fault_ns;     ///< when each fault of the case began
  std::vector<StationExchange> station;   ///< a rotctld station's lines and answers
  /// What the run kept (the case's record:); the metrics it cannot give are NaN.
  CaseRecord record;
  /// A decimated record: what was counted of every sample read (telemetry lost, truth gaps).
  std::optional<StreamCounts> stream;
};

/// What the beacon metrics need to know of the case (bench/run/tracking_metrics.hpp).
struct TrackingFacts {
  std::int64_t centre_period_ns = 0;  ///< the scan centre's period; 0: the boresight itself
  std::int64_t acquire_from_ns = -1;  ///< the tracking-mode command; -1: none
  std::int64_t signal_back_ns = -1;   ///< the end of the last receiver fault; -1: none
};

/// What the metrics need to know of the plant (the drives' node ids and their joint ranges) and
/// of the case's tracking.
struct PlantFacts {
  can::NodeMap nodes = can::kDefaultNodeMap;
  TrackingFacts tracking{};
  std::array<double, 3> min_joint_rad{};
  std::array<double, 3> max_joint_rad{};
};

/// Truth samples within this of a telemetry sample count as the same instant (real time; in
/// virtual time they coincide).
inline constexpr std::int64_t kTruthMatchNs = 5'000'000;

/// A cycle's SYNC is on the bus before the next cycle begins: the controller sends it first in
/// the cycle, at the highest priority but NMT's.
inline constexpr std::int64_t kSyncMatchNs = 10'000'000;

/// Fills data.frame_bits from data.frames.
void count_frame_bits(Collected& data);

/// For each telemetry sample, the bus time of the SYNC its cycle sent: the first SYNC on the bus
/// from its wake-up on, before the next sample's wake-up and within kSyncMatchNs; -1 when the
/// bus lost it (or held it past the next cycle).
std::vector<std::int64_t> sync_bus_times(const Collected& data);

/// Every metric of kMetricNames over [from_ns, to_ns); NaN where a metric does not apply.
/// Also "truth_samples" and "targeted_samples": the truth samples in the window, and those of
/// them the target covers (the pointing metrics' sample count).
std::map<std::string, double> metrics_of(const Collected& data, const PlantFacts& plant,
                                         const TargetOracle& target, std::int64_t from_ns,
                                         std::int64_t to_ns);

/// The true site boresight of a truth sample (ENU unit vector).
Eigen::Vector3d site_boresight(const zenith_plant_PlantTruth& truth);

/// The bench's target at a hold-where-it-is trajectory's start: the true site boresight of the
/// first truth sample at or after it. False when the truth has none.
bool set_initial_target(TargetOracle& target, const std::vector<zenith_plant_PlantTruth>& truth);

/// The truth sample nearest to t_ns within kTruthMatchNs, or nullptr. `truth` sorted by time.
const zenith_plant_PlantTruth* truth_near(const std::vector<zenith_plant_PlantTruth>& truth,
                                          std::int64_t t_ns);

}  // namespace zenith::bench
