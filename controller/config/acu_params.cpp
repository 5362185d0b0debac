// The tables: one line per key. A range here is the only one the file's reader knows; the docs
// table and the example are generated from these lines.
#include "controller/config/acu_params.hpp"

#include <array>

namespace zenith::ctl::params {
namespace {

constexpr Range kAngle = Range::above(0.0, 180.0);
constexpr auto kCycles = static_cast<double>(kMaxCycles);

using S = SupervisionConfig;
const std::array<Param<S>, 7> kSupervision{{
    {"encoder_missing_hold_cycles", Unit::kCount, Range::at_least(1.0, kCycles),
     "cycles without an encoder frame before the hold", &S::encoder_missing_hold_cycles},
    {"encoder_missing_quick_stop_cycles", Unit::kCount, Range::at_least(0.0, kCycles),
     "further cycles before the quick stop", &S::encoder_missing_quick_stop_cycles},
    {"beta_alpha_threshold_deg", Unit::kDegree, kAngle,
     "largest angle between the beta and alpha estimates", &S::beta_alpha_threshold_rad},
    {"beta_alpha_debounce_cycles", Unit::kCount, Range::at_least(1.0, kCycles),
     "consecutive cycles beyond it", &S::beta_alpha_debounce_cycles},
    {"following_error_threshold_deg", Unit::kDegree, kAngle, "largest drive following error",
     &S::following_error_threshold_rad},
    {"following_error_debounce_cycles", Unit::kCount, Range::at_least(1.0, kCycles),
     "consecutive cycles beyond it", &S::following_error_debounce_cycles},
    {"command_limited_cycles", Unit::kCount, Range::at_least(0.0, kCycles),
     "a fault when the limits hold the target longer", &S::command_limited_cycles},
}};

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

std::span<const Param<SupervisionConfig>> supervision_params() { return kSupervision; }
std::span<const Param<LoopConfig>> loop_params() { return kLoop; }

std::vector<DocRow> supervision_rows(const SupervisionConfig& s) {
  std::vector<DocRow> rows;
  append_rows(rows, supervision_params(), s, "");
  return rows;
}

std::vector<DocRow> loop_rows(const LoopConfig& l) {
  std::vector<DocRow> rows;
  append_rows(rows, loop_params(), l, "");
  rows.insert(rows.begin() + kLoopCpusIndex, DocRow{"cpus", "list of distinct CPUs, 0..1023", "[]",
                                                    "affinity of the loop thread; empty: any"});
  return rows;
}

}  // namespace zenith::ctl::params
