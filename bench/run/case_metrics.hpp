// The metrics of a case run (DESIGN.md §7, issue 6 §4) from what the bench collected: the
// controller's telemetry, the plant's truth and the bus traffic, all in case time (ns from case
// start). Pure functions of the data: bench/run/test/case_metrics_test.cpp feeds them
// synthetic runs.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "acu.h"
#include "bench/cases/test_case.hpp"
#include "bench/run/case_commands.hpp"
#include "can_frames/bus/bus.hpp"
#include "can_frames/frames/node_map.hpp"
#include "plant_truth.h"

namespace zenith::bench {

struct Collected {
  std::vector<zenith_acu_AcuTelemetry> telemetry;  ///< every controller run, in order
  std::vector<zenith_plant_PlantTruth> truth;
  std::vector<can::TimedFrame> frames;
  std::vector<Command> commands;       ///< the commands sent, in order (case time)
  std::vector<std::int64_t> fault_ns;  ///< when each fault of the case began
};

/// What the metrics need to know of the plant: the drives' node ids and their joint ranges.
struct PlantFacts {
  can::NodeMap nodes = can::kDefaultNodeMap;
  std::array<double, 3> min_joint_rad{};
  std::array<double, 3> max_joint_rad{};
};

/// Truth samples within this of a telemetry sample count as the same instant (real time; in
/// virtual time they coincide).
inline constexpr std::int64_t kTruthMatchNs = 5'000'000;

/// Every metric of kMetricNames over [from_ns, to_ns); NaN where a metric does not apply.
std::map<std::string, double> metrics_of(const Collected& data, const PlantFacts& plant,
                                         std::int64_t from_ns, std::int64_t to_ns);

/// The direction the bench asked for at t_ns (site frame unit vector: x east, y north, z up)
/// from the commands sent: the last point-to, or the program track's table between its first
/// and last point (none outside it, e.g. during the acquisition slew). False when none.
bool reference_at(const std::vector<Command>& commands, std::int64_t t_ns, double (&out)[3]);

/// The truth sample nearest to t_ns within kTruthMatchNs, or nullptr. `truth` sorted by time.
const zenith_plant_PlantTruth* truth_near(const std::vector<zenith_plant_PlantTruth>& truth,
                                          std::int64_t t_ns);

}  // namespace zenith::bench
