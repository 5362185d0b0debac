#include "bench/run/case_metrics.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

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

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::min(i == 0 ? 0 : i - 1, v.size() - 1)];
}
double max_of(const std::vector<double>& v) {
  return v.empty() ? kNaN : *std::max_element(v.begin(), v.end());
}

bool operational(const zenith_acu_AcuTelemetry& t) {
  return t.state == zenith_acu_kStateHolding || t.state == zenith_acu_kStateTracking;
}

// Pointing error: the true boresight against the commanded one, while the controller points.
struct Pointing {
  std::vector<double> errors;
  std::vector<std::int64_t> t_ns;
  std::vector<double> estimation_errors;
};

Pointing pointing(const Collected& d, std::int64_t from, std::int64_t to) {
  Pointing p;
  for (const auto& t : d.telemetry) {
    if (t.t_ns < from || t.t_ns >= to || !operational(t)) continue;
    const auto* tr = truth_near(d.truth, t.t_ns);
    if (tr == nullptr) continue;
    p.errors.push_back(angle_deg(vec(tr->boresight_base), vec(t.commanded_boresight)));
    p.t_ns.push_back(t.t_ns);
    if (t.beta_estimate_valid) {
      p.estimation_errors.push_back(angle_deg(vec(tr->boresight_base), vec(t.beta_estimate)));
    }
  }
  return p;
}

double rms(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double sum = 0;
  for (const double x : v) sum += x * x;
  return std::sqrt(sum / static_cast<double>(v.size()));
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
  m["telemetry_lost"] = lost;
  m["deadline_misses"] = misses;
}

// From the controller's telemetry: how late it woke and how long it computed, per cycle.
void controller_timing(const Collected& d, std::int64_t from, std::int64_t to,
                       std::map<std::string, double>& m) {
  std::vector<double> wake_us, compute_us;
  for (const auto& t : d.telemetry) {
    if (t.t_ns < from || t.t_ns >= to || t.t_ns < 1 * kS) continue;
    wake_us.push_back(static_cast<double>(t.wake_latency_ns) * 1e-3);
    compute_us.push_back(static_cast<double>(t.compute_ns) * 1e-3);
  }
  m["wake_latency_p99_us"] = quantile(wake_us, 0.99);
  m["wake_latency_max_us"] = max_of(wake_us);
  m["compute_p99_us"] = quantile(compute_us, 0.99);
  m["compute_max_us"] = max_of(compute_us);
}

// From bus timestamps: the SYNC period and each drive's target after each SYNC.
void bus_timing(const Collected& d, const PlantFacts& plant, std::int64_t from, std::int64_t to,
                std::map<std::string, double>& m) {
  std::vector<double> jitter_us, latency_us;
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
  std::vector<double> periods_us, age_us;
  std::array<std::int64_t, 3> last_encoder{-1, -1, -1};
  std::int64_t bits = 0, first_frame = -1, last_frame = -1;
  for (const auto& f : d.frames) {
    if (f.t_ns < from || f.t_ns >= to) continue;
    bits += can::sim::frame_bits(f.frame);
    if (first_frame < 0) first_frame = f.t_ns;
    last_frame = f.t_ns;
    for (int leg = 0; leg < 3; ++leg) {
      if (f.frame.id == 0x180u + plant.nodes.encoder_nodes[leg]) last_encoder[leg] = f.t_ns;
    }
    if (f.frame.id == kSyncId) {
      close_cycle();
      // The first second is start-up: the controller configures the nodes.
      if (previous_sync >= 0 && f.t_ns > 1 * kS) {
        jitter_us.push_back(std::abs(static_cast<double>(f.t_ns - previous_sync - kSyncPeriodNs)) *
                            1e-3);
        periods_us.push_back(static_cast<double>(f.t_ns - previous_sync) * 1e-3);
      }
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
  m["sync_jitter_p50_us"] = quantile(jitter_us, 0.50);
  m["sync_jitter_p99_us"] = quantile(jitter_us, 0.99);
  m["sync_jitter_p999_us"] = quantile(jitter_us, 0.999);
  m["sync_jitter_max_us"] = max_of(jitter_us);
  if (!periods_us.empty()) {
    double sum = 0;
    for (const double p : periods_us) sum += p;
    m["sync_period_mean_us"] = sum / static_cast<double>(periods_us.size());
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

Eigen::Vector3d site_vector(double az_deg, double el_deg) {
  const double az = az_deg * M_PI / 180.0, el = el_deg * M_PI / 180.0;
  return {std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el)};
}

// The controller's commanded direction against the one the bench asked for.
void track_error(const Collected& d, std::int64_t from, std::int64_t to,
                 std::map<std::string, double>& m) {
  std::vector<double> errors;
  for (const auto& t : d.telemetry) {
    if (t.t_ns < from || t.t_ns >= to || !operational(t)) continue;
    double ref[3];
    if (!reference_at(d.commands, t.t_ns, ref)) continue;
    errors.push_back(angle_deg(vec(ref), site_vector(t.commanded_az_deg, t.commanded_el_deg)));
  }
  m["track_error_rms_deg"] = rms(errors);
  m["track_error_max_deg"] = max_of(errors);
}

}  // namespace

bool reference_at(const std::vector<Command>& commands, std::int64_t t, double (&out)[3]) {
  const Command* in_effect = nullptr;
  for (const Command& c : commands) {
    if (c.at_ns <= t) in_effect = &c;
  }
  if (in_effect == nullptr) return false;
  Eigen::Vector3d v;
  if (in_effect->kind == zenith_acu_kCommandPointTo) {
    v = site_vector(in_effect->az_deg, in_effect->el_deg);
  } else if (in_effect->kind == zenith_acu_kCommandProgramTrack) {
    const auto& p = in_effect->points;
    if (p.size() < 2 || t < p.front().t_ns || t > p.back().t_ns) return false;
    const auto it =
        std::upper_bound(p.begin(), p.end(), t,
                         [](std::int64_t x, const zenith_acu_TrackPoint& q) { return x < q.t_ns; });
    const auto& b = it == p.end() ? p.back() : *it;
    const auto& a = it == p.end() ? *(it - 2) : *(it - 1);
    const double f = static_cast<double>(t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
    v = ((1.0 - f) * site_vector(a.az_deg, a.el_deg) + f * site_vector(b.az_deg, b.el_deg))
            .normalized();
  } else {
    return false;
  }
  for (int i = 0; i < 3; ++i) out[i] = v[i];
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
                                         std::int64_t from, std::int64_t to) {
  std::map<std::string, double> m;
  for (const auto name : kMetricNames) m[std::string(name)] = kNaN;
  const Pointing p = pointing(d, from, to);
  m["pointing_error_rms_deg"] = rms(p.errors);
  m["pointing_error_p95_deg"] = quantile(p.errors, 0.95);
  m["pointing_error_max_deg"] = max_of(p.errors);
  m["estimation_error_rms_deg"] = rms(p.estimation_errors);
  track_error(d, from, to, m);
  // Settled: the error stays below 0.02° from then on, counted from the last command.
  if (!d.commands.empty()) {
    std::int64_t last = d.commands.front().at_ns;
    for (const Command& c : d.commands) last = std::max(last, c.at_ns);
    std::int64_t last_above = last;
    bool any = false;
    const Pointing after = pointing(d, last, to);
    for (std::size_t i = 0; i < after.errors.size(); ++i) {
      any = true;
      if (after.errors[i] > kSettledDeg) last_above = after.t_ns[i];
    }
    if (any) m["settle_time_s"] = static_cast<double>(last_above - last) * 1e-9;
  }
  telemetry_counts(d, m);
  controller_timing(d, from, to, m);
  bus_timing(d, plant, from, to, m);
  // Faults: from the first fault's start to the controller's detection and to a safe state.
  if (!d.fault_ns.empty()) {
    const std::int64_t at = *std::min_element(d.fault_ns.begin(), d.fault_ns.end());
    for (const auto& t : d.telemetry) {
      if (t.t_ns < at) continue;
      if (std::isnan(m["fault_detect_ms"]) && t.faults != 0) {
        m["fault_detect_ms"] = static_cast<double>(t.t_ns - at) * 1e-6;
      }
      const bool drives_off =
          t.drive_state[0] != 5 && t.drive_state[1] != 5 && t.drive_state[2] != 5;
      const bool safe = t.reaction == 1 || drives_off;  // hold (frozen targets) or all stopped
      if (std::isnan(m["safe_state_ms"]) && t.faults != 0 && safe) {
        m["safe_state_ms"] = static_cast<double>(t.t_ns - at) * 1e-6;
      }
    }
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
  if (!d.telemetry.empty()) m["fault_latches"] = latches;
  // Targets the plant's drives followed outside their joint range (its end stops).
  double outside = 0;
  bool any_truth = false;
  for (const auto& s : d.truth) {
    if (s.t_ns < from || s.t_ns >= to) continue;
    any_truth = true;
    for (int leg = 0; leg < 3; ++leg) {
      // A target counts while the drive follows it (CiA 402 operation enabled).
      if ((s.drives[leg].statusword & 0x6F) != 0x27) continue;
      const double q = s.drives[leg].target_joint_rad;
      if (q < plant.min_joint_rad[leg] || q > plant.max_joint_rad[leg]) ++outside;
    }
  }
  if (any_truth) m["targets_outside_limits"] = outside;
  return m;
}

}  // namespace zenith::bench
