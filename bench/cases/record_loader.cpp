#include "bench/cases/record_loader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "bench/cases/case_bounds.hpp"

namespace zenith::bench {
namespace {

// From the bus frames alone, or matched with them.
constexpr auto kBusMetrics = std::to_array<std::string_view>(
    {"sync_period_mean_us", "sync_period_p50_us", "sync_jitter_p50_us", "sync_jitter_p99_us",
     "sync_jitter_p999_us", "sync_jitter_max_us", "sync_lost", "sync_stamp_missing",
     "sync_stamp_error_max_us", "target_latency_p99_us", "target_latency_max_us", "targets_missed",
     "encoder_age_p99_us", "encoder_age_max_us", "bus_load"});

// What needs every sample: an extreme (a brief excursion falls between the kept samples), a
// per-cycle timing figure, the SYNC matched to consecutive cycles, a fault's timing in
// milliseconds, a count of samples.
constexpr auto kEverySampleMetrics = std::to_array<std::string_view>(
    {// extremes, and the settling time (the last excursion)
     "pointing_error_max_deg", "settle_time_s", "command_error_max_deg", "track_error_max_deg",
     "beacon_centre_error_max_deg",
     // per cycle, and the SYNC of consecutive cycles
     "sync_period_mean_us", "sync_period_p50_us", "sync_jitter_p50_us", "sync_jitter_p99_us",
     "sync_jitter_p999_us", "sync_jitter_max_us", "sync_lost", "sync_stamp_missing",
     "sync_stamp_error_max_us", "targets_missed", "wake_latency_p99_us", "wake_latency_max_us",
     "compute_p99_us", "compute_max_us",
     // a fault's timing in milliseconds, and a count of samples
     "fault_detect_ms", "safe_state_ms", "drives_stopped_ms", "targets_outside_limits"});

bool listed(std::string_view metric, const auto& list) {
  return std::find(list.begin(), list.end(), metric) != list.end();
}

}  // namespace

bool long_record_allowed(const CaseRecord& record, bool virtual_time) noexcept {
  return virtual_time && !record.bus_log && record.every_s && *record.every_s >= kMinLongCaseEveryS;
}

std::size_t kept_samples_per_s(const CaseRecord& record) noexcept {
  if (!record.every_s) return kSamplesPerSecondReserved;
  const auto kept = static_cast<std::size_t>(std::ceil(1.0 / *record.every_s)) + 1;
  return std::min(kept, kSamplesPerSecondReserved);
}

std::string_view record_loss_reason(std::string_view metric, const CaseRecord& record) noexcept {
  if (!record.bus_log && listed(metric, kBusMetrics)) {
    return "it comes from the bus frames, and record.bus_log is false";
  }
  if (record.decimates() && listed(metric, kEverySampleMetrics)) {
    return "it needs every telemetry or truth sample, and record.every_s keeps one per every_s";
  }
  return {};
}

namespace case_yaml {

CaseRecord parse_record(const YamlReader& r, const Entry& e) {
  const Fields f(r, e.value, e.loc, {"every_s", "bus_log"});
  if (!e.value.IsMap()) r.expected(e.value, e.loc, "a mapping {every_s, bus_log}");
  CaseRecord record;
  record.line = e.loc.line;
  if (const Entry* x = f.find("every_s")) {
    record.every_s = r.number_within(x->value, x->loc, kMinRecordEveryS, kMaxRecordEveryS);
  }
  if (const Entry* x = f.find("bus_log")) record.bus_log = r.boolean(x->value, x->loc);
  return record;
}

void check_recorded(const YamlReader& r, const Loc& at, const std::string& metric,
                    const CaseRecord& record) {
  const std::string_view why = record_loss_reason(metric, record);
  if (why.empty()) return;
  r.fail(at, fmt::format("{} cannot be judged with the record of line {}: {} (docs/test-cases.md, "
                         "\"record\")",
                         metric, record.line, why));
}

}  // namespace case_yaml
}  // namespace zenith::bench
