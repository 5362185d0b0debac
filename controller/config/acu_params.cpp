// The table of loop: one line per key. A range here is the only one the file's reader knows; the
// docs table and the example are generated from these lines.
#include "controller/config/acu_params.hpp"

#include <array>

namespace zenith::ctl::params {
namespace {

using L = LoopConfig;
const std::array<Param<L>, 7> kLoop{{
    {"cycle_ms", Unit::kMsAsNs, Range::above(0.0, 1000.0), "SYNC period, also the control cycle",
     &L::cycle_ns},
    {"input_window_ms", Unit::kMsAsNs, Range::above(0.0, 1000.0),
     "wait for the drives' TPDOs after SYNC; below cycle_ms", &L::input_window_ns},
    {"rt_priority", Unit::kCount, Range::at_least(0.0, 99.0),
     "SCHED_FIFO priority; 0: normal policy", &L::rt_priority},
    {"lock_memory", Unit::kFlag, {}, "mlockall and prefaulting", &L::lock_memory},
    {"enable_on_start",
     Unit::kFlag,
     {},
     "enable and hold once the network is up",
     &L::enable_on_start},
    {"shutdown_timeout_s", Unit::kSAsNs, Range::above(0.0, kMaxDurationS),
     "for disabling the drives after SIGTERM", &L::shutdown_timeout_ns},
    {"telemetry_ring_samples", Unit::kCount, Range::at_least(1.0, 1 << 20),
     "telemetry that may queue for DDS", &L::telemetry_ring_samples},
}};

}  // namespace

std::span<const Param<LoopConfig>> loop_params() { return kLoop; }

std::vector<DocRow> loop_rows(const LoopConfig& l) {
  std::vector<DocRow> rows;
  append_rows(rows, loop_params(), l, "");
  rows.insert(rows.begin() + kLoopCpusIndex, DocRow{"cpus", "list of distinct CPUs, 0..1023", "[]",
                                                    "affinity of the loop thread; empty: any"});
  return rows;
}

}  // namespace zenith::ctl::params
