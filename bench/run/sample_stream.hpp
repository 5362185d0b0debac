// A decimated record (`record: {every_s}`, bench/cases/case_record.hpp): every telemetry and
// truth sample is read and counted as it arrives, and only some are kept. What the metrics need
// of every sample (the lost ones, the gaps in the truth) is counted here on the way, the same
// way as from a full record; the kept samples are those at the record's grid and the last of
// each controller run (its counters' final values).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "acu.h"
#include "plant_truth.h"

namespace zenith::bench {

/// The gaps between consecutive samples of a series of period `period_ns`: the samples missing
/// in them (a gap over 1.5 periods misses round(gap / period) - 1), and the longest.
struct GapCount {
  std::int64_t period_ns = 10'000'000;
  double lost = 0;
  std::int64_t worst_gap_ns = 0;
  std::int64_t worst_at_ns = 0;  ///< the sample before the longest gap
  std::int64_t last_ns = -1;     ///< the last sample; -1 before the first
  std::size_t samples = 0;

  void add(std::int64_t t_ns) {
    if (last_ns >= 0) {
      const std::int64_t gap = t_ns - last_ns;
      if (gap > period_ns + period_ns / 2) lost += missing(gap);
      if (gap > worst_gap_ns) {
        worst_gap_ns = gap;
        worst_at_ns = last_ns;
      }
    }
    last_ns = t_ns;
    ++samples;
  }
  double missing(std::int64_t gap_ns) const {
    return std::max(0.0,
                    std::round(static_cast<double>(gap_ns) / static_cast<double>(period_ns)) - 1);
  }
};

/// Telemetry lost by its sequence numbers: each controller run numbers its samples from 0, so
/// a run of n samples ending at seq s lost s + 1 - n (a seq not above the one before begins a
/// new run).
struct SeqLoss {
  double lost = 0;
  bool any = false;
  std::uint64_t last_seq = 0;

  /// True when `seq` begins a new run.
  bool add(std::uint64_t seq) {
    const bool new_run = !any || seq <= last_seq;
    lost += static_cast<double>(new_run ? seq : seq - last_seq - 1);
    last_seq = seq;
    any = true;
    return new_run;
  }
};

/// What a decimated record counted of every sample it read, in case time.
struct StreamCounts {
  double telemetry_lost = 0;
  std::int64_t telemetry_last_ns = -1;  ///< the last telemetry read; -1: none
  GapCount truth;
  /// The controller's stays in its fault state: the first and last sample of each.
  std::vector<std::pair<std::int64_t, std::int64_t>> fault_spans_ns;
};

/// Keeps the first sample at or after each multiple of `every_ns` (case time) and the last
/// sample of each run (flush() at a new run and at the end). Samples at or after `end_ns` (bus
/// time) are neither kept nor read: in virtual time the record ends there.
template <class Sample>
class Decimator {
 public:
  Decimator(std::int64_t every_ns, std::int64_t t0_ns, std::int64_t end_ns)
      : every_ns_(every_ns), t0_ns_(t0_ns), end_ns_(end_ns) {}

  /// Reads `s`; appends to `kept` what is kept. `new_run`: `s` begins a run, so the sample
  /// before it was the last of its run.
  void add(const Sample& s, bool new_run, std::vector<Sample>& kept) {
    if (new_run) flush(kept);
    previous_ns_ = last_ns_;
    last_ns_ = s.t_ns;
    const std::int64_t t = s.t_ns - t0_ns_;
    if (t >= next_keep_ns_) {
      kept.push_back(s);
      pending_.reset();
      next_keep_ns_ = (t / every_ns_ + 1) * every_ns_;
    } else {
      pending_ = s;
    }
  }
  /// Keeps the last sample read, unless it was kept.
  void flush(std::vector<Sample>& kept) {
    if (pending_) kept.push_back(*pending_);
    pending_.reset();
  }
  bool wanted(const Sample& s) const { return s.t_ns < end_ns_; }
  /// The last two samples read (bus time; -1: none).
  std::int64_t last_ns() const { return last_ns_; }
  std::int64_t previous_ns() const { return previous_ns_; }

 private:
  std::int64_t every_ns_, t0_ns_, end_ns_;
  std::int64_t next_keep_ns_ = INT64_MIN;
  std::int64_t last_ns_ = -1, previous_ns_ = -1;
  std::optional<Sample> pending_;
};

/// The controller's telemetry and the plant's truth of one run, decimated as they are read.
class RecordStreams {
 public:
  /// Bus times: `t0_ns` is case time 0; samples from `end_ns` on are dropped.
  RecordStreams(std::int64_t every_ns, std::int64_t t0_ns, std::int64_t end_ns,
                std::int64_t truth_period_ns);

  /// Reads `read` (in arrival order), appending what is kept.
  void add_telemetry(const std::vector<zenith_acu_AcuTelemetry>& read,
                     std::vector<zenith_acu_AcuTelemetry>& kept);
  void add_truth(const std::vector<zenith_plant_PlantTruth>& read,
                 std::vector<zenith_plant_PlantTruth>& kept);
  /// At the end: keeps the last sample of each series.
  void flush(std::vector<zenith_acu_AcuTelemetry>& telemetry,
             std::vector<zenith_plant_PlantTruth>& truth);

  const Decimator<zenith_acu_AcuTelemetry>& telemetry() const { return telemetry_; }
  const Decimator<zenith_plant_PlantTruth>& truth() const { return truth_; }
  /// What was counted, in case time.
  StreamCounts counts() const;

 private:
  std::int64_t t0_ns_;
  Decimator<zenith_acu_AcuTelemetry> telemetry_;
  Decimator<zenith_plant_PlantTruth> truth_;
  SeqLoss telemetry_seq_;
  GapCount truth_gaps_;
  std::vector<std::pair<std::int64_t, std::int64_t>> fault_spans_ns_;
  bool in_fault_ = false;
};

}  // namespace zenith::bench
