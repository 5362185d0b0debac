// The tracking: table. A range here is the only one the key has.
#include "controller/tracking/tracking_params.hpp"

#include <array>

namespace zenith::ctl::tracking::params {
namespace {

using C = TrackingConfig;
constexpr Range kTime = Range::above(0.0, kMaxDurationS);
constexpr Range kDb = Range::above(0.0, 40.0);
constexpr Range kFraction = Range::above(0.0, 1.0);

const std::array<Param<C>, 21> kTracking{{
    {"beamwidth_deg", Unit::kDegree, Range::above(0.0, 30.0), "θ3dB, half-power beamwidth",
     &C::beamwidth_rad},
    {"scan_loss_db", Unit::kNone, Range::above(0.0, 3.0),
     "bound of a scan's mean loss; sets the scan radius", &C::scan_loss_db, "dB"},
    {"scan_period_s", Unit::kSecond, kTime, "conical scan: one circle", &C::scan_period_s},
    {"cross_axis_time_s", Unit::kSecond, kTime, "cross scan: one sweep along one axis",
     &C::cross_axis_time_s},
    {"min_valid_fraction", Unit::kNone, kFraction,
     "share of a period's levels that must be valid for its estimate", &C::min_valid_fraction},
    {"correction_filter_s", Unit::kSecond, kTime, "τ of the filter on the scans' estimate",
     &C::correction_filter_s},
    {"scan_memory_time_s", Unit::kSecond, kTime, "scans: correction held without signal",
     &C::scan_memory_time_s},
    {"correction_decay_s", Unit::kSecond, kTime, "then decays to program track with this τ",
     &C::correction_decay_s},
    {"step_fraction", Unit::kNone, Range::above(0.0, 0.5), "step track: step / θ3dB",
     &C::step_fraction},
    {"settle_time_s", Unit::kSecond, Range::at_least(0.0, 60.0), "after a step, before the dwell",
     &C::settle_time_s},
    {"dwell_time_s", Unit::kSecond, Range::above(0.0, 600.0), "level averaged over this",
     &C::dwell_time_s},
    {"hysteresis_db", Unit::kNone, Range::at_least(0.0, 10.0), "rise that accepts a step",
     &C::hysteresis_db, "dB"},
    {"fade_margin_db", Unit::kNone, kDb, "drop below the tracked peak that is a fade",
     &C::fade_margin_db, "dB"},
    {"step_memory_time_s", Unit::kSecond, kTime, "memory track follows its model this long",
     &C::step_memory_time_s},
    {"memory_window_s", Unit::kSecond, kTime, "corrections fitted by the memory track",
     &C::memory_window_s},
    {"sidelobe_guard_db", Unit::kNone, Range::at_least(0.0, 40.0),
     "level this far below expected_peak_dbm is a sidelobe; 0: off", &C::sidelobe_guard_db, "dB"},
    {"expected_peak_dbm", Unit::kNone, Range::at_least(-200.0, 50.0),
     "beacon level on the main lobe's peak", &C::expected_peak_dbm, "dBm"},
    {"search_pitch_fraction", Unit::kNone, Range::above(0.0, 1.0),
     "spiral search: distance between turns / θ3dB", &C::search_pitch_fraction},
    {"search_radius_fraction", Unit::kNone, Range::above(0.0, 20.0), "spiral search: radius / θ3dB",
     &C::search_radius_fraction},
    {"search_speed_deg_s", Unit::kDegreePerS, Range::above(0.0, 10.0), "speed along the spiral",
     &C::search_speed_rad_s},
    {"receiver_latency_ms", Unit::kMsAsNs, Range::at_least(0.0, 1000.0),
     "level's time = its TPDO's receive time − this", &C::receiver_latency_ns},
}};

}  // namespace

std::span<const Param<C>> tracking_params() { return kTracking; }

std::string check_tracking_ranges(const C& c) {
  return check_ranges(tracking_params(), c, "tracking.");
}

std::vector<DocRow> tracking_rows(const C& c) {
  std::vector<DocRow> rows;
  append_rows(rows, tracking_params(), c, "");
  return rows;
}

}  // namespace zenith::ctl::tracking::params
