// What a run keeps of a case (`record:`, docs/test-cases.md, "record"): every telemetry and
// truth sample, or one per `every_s` of case time, and the bus frames (bus.log) or none. A run
// still reads every sample and counts the lost ones; what it does not keep, the metrics that
// need it cannot be computed from, and those are NaN (record_loss_reason).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace zenith::bench {

/// The shortest `every_s`: a case's cycle (10 ms), and the truth's default period.
inline constexpr double kMinRecordEveryS = 0.01;
/// The longest: a minute. A step-track case's beacon metrics want the truth at 1 Hz or better.
inline constexpr double kMaxRecordEveryS = 60.0;

struct CaseRecord {
  /// Keep the first telemetry and truth sample at or after each multiple of this (case time),
  /// and the last of each controller run; absent: keep every sample.
  std::optional<double> every_s;
  bool bus_log = true;  ///< keep the bus frames and write bus.log
  int line = 0;         ///< of `record:` in the case file; 0 when absent

  bool decimates() const { return every_s.has_value(); }
  /// every_s in ns (0: every sample).
  std::int64_t every_ns() const {
    return every_s ? static_cast<std::int64_t>(*every_s * 1e9 + 0.5) : 0;
  }
};

/// Whether a case may last up to kMaxLongCaseDurationS (case_bounds.hpp): virtual time, no bus
/// frames kept and at most one sample per kMinLongCaseEveryS.
bool long_record_allowed(const CaseRecord& record, bool virtual_time) noexcept;

/// Telemetry (and truth) samples a run reserves room for per second of case: every sample
/// (kSamplesPerSecondReserved), or one per every_s and one more.
std::size_t kept_samples_per_s(const CaseRecord& record) noexcept;

/// Why a metric cannot be computed from what `record` keeps (empty: it can): the bus metrics
/// without bus frames; a maximum, a per-cycle timing figure or a fault's timing without every
/// sample.
std::string_view record_loss_reason(std::string_view metric, const CaseRecord& record) noexcept;

}  // namespace zenith::bench
