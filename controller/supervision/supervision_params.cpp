// The table: one line per key. A range here is the only one check() and the file's reader know.
#include "controller/supervision/supervision_params.hpp"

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

}  // namespace

std::span<const Param<SupervisionConfig>> supervision_params() { return kSupervision; }

std::vector<DocRow> supervision_rows(const SupervisionConfig& s) {
  std::vector<DocRow> rows;
  append_rows(rows, supervision_params(), s, "");
  return rows;
}

}  // namespace zenith::ctl::params
