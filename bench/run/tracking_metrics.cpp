#include "bench/run/tracking_metrics.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "bench/oracle/scan_centre.hpp"
#include "bench/oracle/site_direction.hpp"
#include "bench/run/sample_stats.hpp"

namespace zenith::bench {
namespace {

Eigen::Vector3d vec(const double (&v)[3]) { return {v[0], v[1], v[2]}; }

// The RF truth as series: time, true boresight and beacon (site ENU), the pattern's gain.
struct BeaconSeries {
  std::vector<std::int64_t> t_ns;
  std::vector<Eigen::Vector3d> boresight, beacon;
  std::vector<double> gain_db;
  std::vector<double> centre_error_deg;  ///< NaN where the scan centre is not judged
  std::vector<Eigen::Vector3d> centre;   ///< the scan centre where judged
};

BeaconSeries beacon_series(const Collected& d, std::int64_t period_ns) {
  BeaconSeries s;
  for (const auto& t : d.truth) {
    if (!t.receiver.present) continue;
    s.t_ns.push_back(t.t_ns);
    s.boresight.push_back(vec(t.boresight_site));
    s.beacon.push_back(vec(t.receiver.beacon_site));
    s.gain_db.push_back(t.receiver.gain_db);
  }
  s.centre_error_deg.assign(s.t_ns.size(), std::numeric_limits<double>::quiet_NaN());
  s.centre = s.boresight;
  if (s.t_ns.empty()) return s;
  if (period_ns <= 0) {
    for (std::size_t i = 0; i < s.t_ns.size(); ++i) {
      s.centre_error_deg[i] = angle_between_deg(s.boresight[i], s.beacon[i]);
    }
    return s;
  }
  const std::vector<ScanCentre> c = scan_centres(s.t_ns, s.boresight, period_ns, kMaxCentreGapNs);
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (!c[i].valid) continue;
    s.centre[i] = c[i].direction;
    s.centre_error_deg[i] = angle_between_deg(c[i].direction, s.beacon[i]);
  }
  return s;
}

// From `from_ns` to the first judged sample after which the scan centre's RMS error over the next
// kAcquiredWindowNs (judged samples only, all of them within the record) is within kAcquiredDeg;
// NaN when none before `to_ns`.
double time_to_acquire_s(const BeaconSeries& s, std::int64_t from_ns, std::int64_t to_ns) {
  const std::size_t n = s.t_ns.size();
  std::vector<double> sq(n + 1, 0.0);  // prefix sums of the judged squares and counts
  std::vector<std::size_t> count(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const double e = s.centre_error_deg[i];
    const bool judged = !std::isnan(e);
    sq[i + 1] = sq[i] + (judged ? e * e : 0.0);
    count[i + 1] = count[i] + (judged ? 1 : 0);
  }
  std::size_t hi = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (s.t_ns[i] < from_ns || std::isnan(s.centre_error_deg[i])) continue;
    if (s.t_ns[i] >= to_ns || s.t_ns[i] + kAcquiredWindowNs > s.t_ns.back()) break;
    hi = std::max(hi, i);
    while (hi < n && s.t_ns[hi] < s.t_ns[i] + kAcquiredWindowNs) ++hi;
    const double k = static_cast<double>(count[hi] - count[i]);
    if (k > 0 && std::sqrt((sq[hi] - sq[i]) / k) <= kAcquiredDeg) {
      return static_cast<double>(s.t_ns[i] - from_ns) * 1e-9;
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// The beacon less the scan centre on the site's local axes at the centre: cross-elevation (along
// increasing azimuth) and elevation, degrees (the telemetry's tracking_offset_*_deg).
Eigen::Vector2d offset_on_sky_deg(const Eigen::Vector3d& centre, const Eigen::Vector3d& beacon) {
  // ENU: along increasing azimuth (cos az, −sin az, 0), and up the elevation circle: xel × centre.
  // At the zenith itself, azimuth 0's.
  const Eigen::Vector3d h(centre.y(), -centre.x(), 0.0);
  const Eigen::Vector3d xel = h.norm() > 0.0 ? h.normalized() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d up = xel.cross(centre);
  const Eigen::Vector3d d = beacon - centre;
  return Eigen::Vector2d(d.dot(xel), d.dot(up)) * 180.0 / M_PI;
}

// While a scan tracks: the controller's estimated offset (beacon less its scan centre, on the
// sky) against the true one at the nearest judged truth sample.
double offset_estimate_error_rms_deg(const Collected& d, const BeaconSeries& s, std::int64_t from,
                                     std::int64_t to) {
  std::vector<double> errors;
  for (const auto& t : d.telemetry) {
    if (t.t_ns < from || t.t_ns >= to || t.tracking_state != zenith_acu_kTrackingStateTracking) {
      continue;
    }
    if (t.tracking_mode != zenith_acu_kTrackingConical &&
        t.tracking_mode != zenith_acu_kTrackingCross) {
      continue;
    }
    const auto it = std::lower_bound(s.t_ns.begin(), s.t_ns.end(), t.t_ns);
    if (it == s.t_ns.end() || *it - t.t_ns > kTruthMatchNs) continue;
    const auto i = static_cast<std::size_t>(it - s.t_ns.begin());
    if (std::isnan(s.centre_error_deg[i])) continue;
    const Eigen::Vector2d estimated(t.tracking_offset_xel_deg, t.tracking_offset_el_deg);
    errors.push_back((estimated - offset_on_sky_deg(s.centre[i], s.beacon[i])).norm());
  }
  return rms(errors);
}

}  // namespace

void beacon_metrics(const Collected& d, const TrackingFacts& f, std::int64_t from, std::int64_t to,
                    std::map<std::string, double>& m) {
  const BeaconSeries s = beacon_series(d, f.centre_period_ns);
  if (s.t_ns.empty()) return;
  std::vector<double> errors, losses;
  for (std::size_t i = 0; i < s.t_ns.size(); ++i) {
    if (s.t_ns[i] < from || s.t_ns[i] >= to) continue;
    losses.push_back(-s.gain_db[i]);
    if (!std::isnan(s.centre_error_deg[i])) errors.push_back(s.centre_error_deg[i]);
  }
  m["beacon_centre_error_rms_deg"] = rms(errors);
  m["beacon_centre_error_max_deg"] = max_of(errors);
  m["beacon_loss_mean_db"] = mean_of(losses);
  m["beacon_loss_p99_db"] = quantile(losses, 0.99);
  if (f.acquire_from_ns >= 0) m["acquisition_s"] = time_to_acquire_s(s, f.acquire_from_ns, to);
  if (f.signal_back_ns >= 0) m["recovery_s"] = time_to_acquire_s(s, f.signal_back_ns, to);
  m["offset_estimate_error_rms_deg"] = offset_estimate_error_rms_deg(d, s, from, to);
}

}  // namespace zenith::bench
