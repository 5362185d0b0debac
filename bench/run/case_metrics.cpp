#include "bench/run/case_metrics.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "bench/run/sample_stats.hpp"
#include "bench/run/station_metrics.hpp"
#include "bench/run/tracking_metrics.hpp"
#include "can_frames/sim/frame_timing.hpp"

namespace zenith::bench {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kS = 1'000'000'000;
constexpr std::int64_t kSyncPeriodNs = 10 * kMs;
constexpr std::uint32_t kSyncId = 0x080;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kSettledDeg = 0.02;
constexpr std::int64_t kBitrateBps = 1'000'000;  // the built-in bus's and the antenna's

Eigen::Vector3d vec(const double (&v)[3]) { return {v[0], v[1], v[2]}; }
double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
}

bool operational(const zenith_acu_AcuTelemetry& t) {
  return t.state == zenith_acu_kStateHolding || t.state == zenith_acu_kStateTracking;
}

// On the sky: the true site boresight against the bench's own target, at every truth sample of
// the window, whatever the controller says it is doing.
struct SkyPointing {
  std::vector<double> errors;
  std::vector<std::int64_t> t_ns;
  std::size_t samples = 0;  ///< truth samples in the window, targeted or not
};

SkyPointing sky_pointing(const Collected& d, const TargetOracle& target, std::int64_t from,
                         std::int64_t to) {
  SkyPointing p;
  for (const auto& s : d.truth) {
    if (s.t_ns < from || s.t_ns >= to) continue;
    ++p.samples;
    const std::optional<Eigen::Vector3d> want = target.target_at(s.t_ns);
    if (!want) continue;
    p.errors.push_back(angle_between_deg(site_boresight(s), *want));
    p.t_ns.push_back(s.t_ns);
  }
  return p;
}

// Diagnostics in the mount frame, per controller cycle while it points: the true boresight
// against what the controller says it commanded (a controller that does what it thinks right),
// and against its estimate.
struct CommandPointing {
  std::vector<double> command_errors;
  std::vector<double> estimation_errors;
};

CommandPointing command_pointing(const Collected& d, std::int64_t from, std::int64_t to) {
  CommandPointing p;
  for (const auto& t : d.telemetry) {
    if (t.t_ns < from || t.t_ns >= to || !operational(t)) continue;
    const auto* tr = truth_near(d.truth, t.t_ns);
    if (tr == nullptr) continue;
    p.command_errors.push_back(angle_deg(vec(tr->boresight_base), vec(t.commanded_boresight)));
    if (t.beta_estimate_valid) {
      p.estimation_errors.push_back(angle_deg(vec(tr->boresight_base), vec(t.beta_estimate)));
    }
  }
  return p;
}

// Each controller run numbers its telemetry from 0: a gap within a run is a lost sample.
void telemetry_counts(const Collected& d, std::map<std::string, double>& m) {
  if (d.telemetry.empty()) return;
  double lost = 0, misses = 0;
  std::size_t run_start = 0;
  for (std::size_t i = 1; i <= d.telemetry.size(); ++i) {
    if (i < d.telemetry.size() && d.telemetry[i].seq > d.telemetry[i - 1].seq) continue;
    const auto& last = d.telemetry[i - 1];
    lost += static_cast<double>(last.seq + 1) - static_cast<double>(i - run_start);
    misses += static_cast<double>(last.overruns + last.skipped_cycles);
    run_start = i;
  }
  // A decimated record counted the lost ones as it read them (the runs' ends are kept).
  m["telemetry_lost"] = d.stream ? d.stream->telemetry_lost : lost;
  m["deadline_misses"] = misses;
}

// A counter of the controller's telemetry over the window: in each run (its seq starts again at
// 0) the last value in the window less the last one before it (0 when the run began inside it).
double counter_in_window(const Collected& d, std::int64_t from, std::int64_t to,
                         std::uint64_t zenith_acu_AcuTelemetry::*counter) {
  double sum = 0;
  std::uint64_t before = 0, last = 0;
  bool inside = false;
  const auto close_run = [&] {
    if (inside) sum += static_cast<double>(last - std::min(last, before));
    before = last = 0;
    inside = false;
  };
  for (std::size_t i = 0; i < d.telemetry.size(); ++i) {
    const auto& t = d.telemetry[i];
    if (i > 0 && t.seq <= d.telemetry[i - 1].seq) close_run();
    if (t.t_ns < from) {
      before = t.*counter;
    } else if (t.t_ns < to) {
      last = t.*counter;
      inside = true;
    }
  }
  close_run();
  return sum;
}

// The controller's own supervision of the bus: SYNCs it saw late on the bus (after the first
// second, as the SYNC jitter), and frames another node sent on its drives' RPDO COB-IDs.
void controller_counters(const Collected& d, std::int64_t from, std::int64_t to,
                         std::map<std::string, double>& m) {
  if (d.telemetry.empty()) return;
  m["sync_late"] =
      counter_in_window(d, std::max(from, 1 * kS), to, &zenith_acu_AcuTelemetry::sync_late);
  m["foreign_rpdo_frames"] =
      counter_in_window(d, from, to, &zenith_acu_AcuTelemetry::foreign_rpdo_frames);
}

// From the controller's telemetry: how late it woke and how long it computed, per cycle.
void controller_timing(const Collected& d, std::int64_t from, std::int64_t to,
                       std::map<std::string, double>& m) {
  std::vector<double> wake_us, compute_us;
  // After the first second (start-up touches its memory once), from the loop thread's count.
  // A restarted controller counts from 0 again: its count goes on from its first sample.
  bool seen = false;
  unsigned long long previous = 0, faults = 0;
  for (const auto& t : d.telemetry) {
    if (t.t_ns < from || t.t_ns >= to || t.t_ns < 1 * kS) continue;
    wake_us.push_back(static_cast<double>(t.wake_latency_ns) * 1e-3);
    compute_us.push_back(static_cast<double>(t.compute_ns) * 1e-3);
    if (seen && t.page_faults >= previous) faults += t.page_faults - previous;
    previous = t.page_faults;
    seen = true;
  }
  if (seen) m["loop_page_faults"] = static_cast<double>(faults);
  m["wake_latency_p99_us"] = quantile(wake_us, 0.99);
  m["wake_latency_max_us"] = max_of(wake_us);
  m["compute_p99_us"] = quantile(compute_us, 0.99);
  m["compute_max_us"] = max_of(compute_us);
}

// The SYNC period between the SYNCs of consecutive controller cycles that were both on the bus
// (a SYNC the bus lost is counted, not taken for jitter; a skipped deadline is jitter).
void sync_timing(const Collected& d, std::int64_t from, std::int64_t to,
                 std::map<std::string, double>& m) {
  const std::vector<std::int64_t> sync = sync_bus_times(d);
  std::vector<double> jitter_us, periods_us;
  double lost = 0, stamp_missing = 0, stamp_error_us = 0;
  for (std::size_t i = 0; i < d.telemetry.size(); ++i) {
    const auto& t = d.telemetry[i];
    if (t.t_ns < from || t.t_ns >= to || t.t_ns <= 1 * kS) continue;  // the first second: start-up
    // The controller's own stamp (its SYNC's echo) against the bench's recorder.
    if ((t.sync_bus_ns != 0) != (sync[i] >= 0)) {
      ++stamp_missing;
    } else if (sync[i] >= 0) {
      stamp_error_us =
          std::max(stamp_error_us, std::abs(static_cast<double>(t.sync_bus_ns - sync[i])) * 1e-3);
    }
    if (sync[i] < 0) {
      ++lost;
      continue;
    }
    if (i == 0 || sync[i - 1] < 0 || d.telemetry[i - 1].seq + 1 != t.seq) continue;
    const auto period_ns = static_cast<double>(sync[i] - sync[i - 1]);
    jitter_us.push_back(std::abs(period_ns - static_cast<double>(kSyncPeriodNs)) * 1e-3);
    periods_us.push_back(period_ns * 1e-3);
  }
  m["sync_jitter_p50_us"] = quantile(jitter_us, 0.50);
  m["sync_jitter_p99_us"] = quantile(jitter_us, 0.99);
  m["sync_jitter_p999_us"] = quantile(jitter_us, 0.999);
  m["sync_jitter_max_us"] = max_of(jitter_us);
  if (!periods_us.empty()) {
    double sum = 0;
    for (const double p : periods_us) sum += p;
    m["sync_period_mean_us"] = sum / static_cast<double>(periods_us.size());
  }
  m["sync_period_p50_us"] = quantile(periods_us, 0.50);
  if (!d.telemetry.empty()) {
    m["sync_lost"] = lost;
    m["sync_stamp_missing"] = stamp_missing;
    m["sync_stamp_error_max_us"] = stamp_error_us;
  }
}

// From bus timestamps: each drive's target after each SYNC, the encoders' age, the load.
void bus_timing(const Collected& d, const PlantFacts& plant, std::int64_t from, std::int64_t to,
                std::map<std::string, double>& m) {
  std::vector<double> latency_us;
  double missed = 0;
  std::int64_t previous_sync = -1;
  std::array<bool, 3> seen{};
  bool targets_started = false;  // the controller sends targets once the drives are enabled
  // A cycle counts when the controller was pointing then (its telemetry of that cycle): in
  // standby, a fault reaction or a stop it sends no targets on purpose.
  const auto pointing_at = [&](std::int64_t t) {
    const auto it = std::lower_bound(
        d.telemetry.begin(), d.telemetry.end(), t - kTruthMatchNs,
        [](const zenith_acu_AcuTelemetry& s, std::int64_t x) { return s.t_ns < x; });
    return it != d.telemetry.end() && it->t_ns <= t + kTruthMatchNs && operational(*it);
  };
  const auto close_cycle = [&] {
    if (previous_sync < 0 || !targets_started || !pointing_at(previous_sync)) return;
    for (const bool s : seen) missed += s ? 0 : 1;
  };
  std::vector<double> age_us;
  std::array<std::int64_t, 3> last_encoder{-1, -1, -1};
  std::int64_t bits = 0, first_frame = -1, last_frame = -1;
  const bool counted = d.frame_bits.size() == d.frames.size();
  for (std::size_t i = 0; i < d.frames.size(); ++i) {
    const can::TimedFrame& f = d.frames[i];
    if (f.t_ns < from || f.t_ns >= to) continue;
    bits += counted ? d.frame_bits[i] : can::sim::frame_bits(f.frame);
    if (first_frame < 0) first_frame = f.t_ns;
    last_frame = f.t_ns;
    for (int leg = 0; leg < 3; ++leg) {
      if (f.frame.id == 0x180u + plant.nodes.encoder_nodes[leg]) last_encoder[leg] = f.t_ns;
    }
    if (f.frame.id == kSyncId) {
      close_cycle();
      // The newest sample of each encoder the controller can use at this SYNC; the oldest of
      // the three counts.
      if (f.t_ns > 1 * kS && *std::min_element(last_encoder.begin(), last_encoder.end()) >= 0) {
        const std::int64_t oldest = *std::min_element(last_encoder.begin(), last_encoder.end());
        age_us.push_back(static_cast<double>(f.t_ns - oldest) * 1e-3);
      }
      previous_sync = f.t_ns;
      seen = {};
      continue;
    }
    for (int leg = 0; leg < 3; ++leg) {
      if (f.frame.id != 0x200u + plant.nodes.drive_nodes[leg] || previous_sync < 0) continue;
      targets_started = true;
      if (!seen[leg]) latency_us.push_back(static_cast<double>(f.t_ns - previous_sync) * 1e-3);
      seen[leg] = true;
    }
  }
  m["encoder_age_p99_us"] = quantile(age_us, 0.99);
  m["encoder_age_max_us"] = max_of(age_us);
  if (last_frame > first_frame) {
    m["bus_load"] =
        static_cast<double>(bits) /
        (static_cast<double>(kBitrateBps) * static_cast<double>(last_frame - first_frame) * 1e-9);
  }
  m["target_latency_p99_us"] = quantile(latency_us, 0.99);
  m["target_latency_max_us"] = max_of(latency_us);
  m["targets_missed"] = targets_started ? missed : kNaN;
}

// The controller's commanded direction against the bench's target: shows a controller that
// points well at the wrong thing.
void track_error(const Collected& d, const TargetOracle& target, std::int64_t from, std::int64_t to,
                 std::map<std::string, double>& m) {
  std::vector<double> errors;
  for (const auto& t : d.telemetry) {
    if (t.t_ns < from || t.t_ns >= to || !operational(t)) continue;
    const std::optional<Eigen::Vector3d> want = target.target_at(t.t_ns);
    if (!want) continue;
    errors.push_back(angle_between_deg(*want, site_unit(t.commanded_az_deg, t.commanded_el_deg)));
  }
  m["track_error_rms_deg"] = rms(errors);
  m["track_error_max_deg"] = max_of(errors);
}

// CiA 402 statusword: the state bits, and their value in "operation enabled", the only state in
// which a drive follows its targets.
constexpr std::uint16_t kStateBits = 0x6F;
constexpr std::uint16_t kOperationEnabled = 0x27;

bool operation_enabled(const zenith_plant_DriveTruth& drive) {
  return (drive.statusword & kStateBits) == kOperationEnabled;
}

// A drive is safe when it no longer follows targets (CiA 402 not operation enabled: disabled,
// quick stop, fault) or its target is frozen (a hold: the drive's own servo keeps it still).
// A target is frozen from the first sample that holds its final value: compared with the next
// sample (the last with the one before).
bool drive_safe(const zenith_plant_DriveTruth& now, const zenith_plant_DriveTruth& other) {
  if (!operation_enabled(now)) return true;
  return now.target_joint_rad == other.target_joint_rad;
}

// From the fault to the first truth sample after which every drive stays safe to `to`.
double safe_state_ms(const std::vector<zenith_plant_PlantTruth>& truth, std::int64_t at,
                     std::int64_t to) {
  std::int64_t safe_since = -1;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const auto& s = truth[i];
    if (s.t_ns < at) continue;
    if (s.t_ns >= to) break;
    const bool last = i + 1 == truth.size() || truth[i + 1].t_ns >= to;
    if (last && i == 0) break;  // one sample: nothing to compare with
    const auto& other = last ? truth[i - 1] : truth[i + 1];
    bool safe = true;
    for (int leg = 0; leg < 3; ++leg) safe = safe && drive_safe(s.drives[leg], other.drives[leg]);
    if (!safe) {
      safe_since = -1;
    } else if (safe_since < 0) {
      safe_since = s.t_ns;
    }
  }
  return safe_since < 0 ? kNaN : static_cast<double>(safe_since - at) * 1e-6;
}

// From the fault to the first truth sample after which every drive stays stopped (CiA 402 not
// operation enabled: switch on disabled, ready, switched on, quick stop active, fault) to `to`.
double drives_stopped_ms(const std::vector<zenith_plant_PlantTruth>& truth, std::int64_t at,
                         std::int64_t to) {
  std::int64_t stopped_since = -1;
  for (const auto& s : truth) {
    if (s.t_ns < at) continue;
    if (s.t_ns >= to) break;
    bool stopped = true;
    for (int leg = 0; leg < 3; ++leg) stopped = stopped && !operation_enabled(s.drives[leg]);
    if (!stopped) {
      stopped_since = -1;
    } else if (stopped_since < 0) {
      stopped_since = s.t_ns;
    }
  }
  return stopped_since < 0 ? kNaN : static_cast<double>(stopped_since - at) * 1e-6;
}

}  // namespace

Eigen::Vector3d site_boresight(const zenith_plant_PlantTruth& t) { return vec(t.boresight_site); }

void count_frame_bits(Collected& d) {
  d.frame_bits.resize(d.frames.size());
  for (std::size_t i = 0; i < d.frames.size(); ++i) {
    d.frame_bits[i] = static_cast<std::uint8_t>(can::sim::frame_bits(d.frames[i].frame));
  }
}

std::vector<std::int64_t> sync_bus_times(const Collected& d) {
  std::vector<std::int64_t> syncs;
  for (const auto& f : d.frames) {
    if (f.frame.id == kSyncId) syncs.push_back(f.t_ns);
  }
  std::vector<std::int64_t> out(d.telemetry.size(), -1);
  for (std::size_t i = 0; i < d.telemetry.size(); ++i) {
    const std::int64_t woke = d.telemetry[i].t_ns;
    std::int64_t until = woke + kSyncMatchNs;
    if (i + 1 < d.telemetry.size()) until = std::min(until, d.telemetry[i + 1].t_ns);
    const auto it = std::lower_bound(syncs.begin(), syncs.end(), woke);
    if (it != syncs.end() && *it < until) out[i] = *it;
  }
  return out;
}

bool set_initial_target(TargetOracle& target, const std::vector<zenith_plant_PlantTruth>& truth) {
  const auto it =
      std::lower_bound(truth.begin(), truth.end(), target.start_ns(),
                       [](const zenith_plant_PlantTruth& s, std::int64_t x) { return s.t_ns < x; });
  if (it == truth.end()) return false;
  target.set_initial_direction(site_boresight(*it).normalized());
  return true;
}

const zenith_plant_PlantTruth* truth_near(const std::vector<zenith_plant_PlantTruth>& truth,
                                          std::int64_t t) {
  const auto it =
      std::lower_bound(truth.begin(), truth.end(), t,
                       [](const zenith_plant_PlantTruth& s, std::int64_t x) { return s.t_ns < x; });
  const zenith_plant_PlantTruth* best = nullptr;
  std::int64_t best_d = kTruthMatchNs + 1;
  if (it != truth.end() && it->t_ns - t < best_d) {
    best = &*it;
    best_d = it->t_ns - t;
  }
  if (it != truth.begin() && t - std::prev(it)->t_ns < best_d) best = &*std::prev(it);
  return best;
}

std::map<std::string, double> metrics_of(const Collected& d, const PlantFacts& plant,
                                         const TargetOracle& target, std::int64_t from,
                                         std::int64_t to) {
  std::map<std::string, double> m;
  for (const auto name : kMetricNames) m[std::string(name)] = kNaN;
  const SkyPointing sky = sky_pointing(d, target, from, to);
  m["truth_samples"] = static_cast<double>(sky.samples);
  m["targeted_samples"] = static_cast<double>(sky.errors.size());
  m["pointing_error_rms_deg"] = rms(sky.errors);
  m["pointing_error_p95_deg"] = quantile(sky.errors, 0.95);
  m["pointing_error_max_deg"] = max_of(sky.errors);
  const CommandPointing cmd = command_pointing(d, from, to);
  m["command_error_rms_deg"] = rms(cmd.command_errors);
  m["command_error_p95_deg"] = quantile(cmd.command_errors, 0.95);
  m["command_error_max_deg"] = max_of(cmd.command_errors);
  m["estimation_error_rms_deg"] = rms(cmd.estimation_errors);
  track_error(d, target, from, to, m);
  // Settled: the error on the sky stays below 0.02° from then on, counted from the last command.
  // A tracking-mode command does not move the target.
  std::int64_t last_command = -1;
  for (const Command& c : d.commands) {
    if (c.kind != zenith_acu_kCommandTrackingMode) last_command = std::max(last_command, c.at_ns);
  }
  if (last_command >= 0) {
    const SkyPointing after = sky_pointing(d, target, last_command, to);
    if (!after.errors.empty()) {
      std::int64_t last_above = last_command;
      for (std::size_t i = 0; i < after.errors.size(); ++i) {
        if (after.errors[i] > kSettledDeg) last_above = after.t_ns[i];
      }
      m["settle_time_s"] = static_cast<double>(last_above - last_command) * 1e-9;
    }
  }
  telemetry_counts(d, m);
  controller_timing(d, from, to, m);
  controller_counters(d, from, to, m);
  bus_timing(d, plant, from, to, m);
  sync_timing(d, from, to, m);
  // Faults: from the first fault's start to the controller's detection (its telemetry) and to a
  // safe state, which the plant's truth shows: the controller's word for it is not enough.
  if (!d.fault_ns.empty()) {
    const std::int64_t at = *std::min_element(d.fault_ns.begin(), d.fault_ns.end());
    for (const auto& t : d.telemetry) {
      if (t.t_ns >= at && t.faults != 0) {
        m["fault_detect_ms"] = static_cast<double>(t.t_ns - at) * 1e-6;
        break;
      }
    }
    m["safe_state_ms"] = safe_state_ms(d.truth, at, to);
    m["drives_stopped_ms"] = drives_stopped_ms(d.truth, at, to);
  }
  // Times the controller went into its fault state: in a case without faults, a latch is the
  // loop giving up (inputs missing, a drive dropping out), whatever the pointing says after.
  double latches = 0;
  bool in_fault = false;
  for (const auto& t : d.telemetry) {
    if (t.t_ns < from || t.t_ns >= to) continue;
    const bool fault = t.state == zenith_acu_kStateFault;
    if (fault && !in_fault) ++latches;
    in_fault = fault;
  }
  if (d.stream) {  // a decimated record: the stays its stream saw, those in the window
    latches = 0;
    for (const auto& [first, last] : d.stream->fault_spans_ns)
      latches += first < to && last >= from ? 1 : 0;
  }
  if (!d.telemetry.empty()) m["fault_latches"] = latches;
  // Of the whole case, whatever the window: a refused command leaves the case without its
  // trajectory.
  m["commands_refused"] = static_cast<double>(d.refused_commands.size());
  // Targets the plant's drives followed outside their joint range (its end stops).
  double outside = 0;
  bool any_truth = false;
  for (const auto& s : d.truth) {
    if (s.t_ns < from || s.t_ns >= to) continue;
    any_truth = true;
    for (int leg = 0; leg < 3; ++leg) {
      // A target counts while the drive follows it (CiA 402 operation enabled).
      if (!operation_enabled(s.drives[leg])) continue;
      const double q = s.drives[leg].target_joint_rad;
      if (q < plant.min_joint_rad[leg] || q > plant.max_joint_rad[leg]) ++outside;
    }
  }
  if (any_truth) m["targets_outside_limits"] = outside;
  beacon_metrics(d, plant.tracking, from, to, m);
  station_metrics(d, from, to, m);
  // What the record did not keep, no metric is made of (bench/cases/case_record.hpp).
  for (const auto name : kMetricNames) {
    if (!record_loss_reason(name, d.record).empty()) m[std::string(name)] = kNaN;
  }
  return m;
}

}  // namespace zenith::bench
