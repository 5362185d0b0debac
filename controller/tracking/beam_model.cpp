#include "controller/tracking/beam_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace zenith::ctl::tracking {
namespace {
// u at the half-power point of [2 J1(u)/u]²: (2 J1(u)/u)² = 1/2.
constexpr double kAiryHalfPowerU = 1.6163;
}  // namespace

BeamModel::BeamModel(const BeamModelParams& params)
    : params_(params), rng_(params.seed), noise_(0.0, params.noise_db) {
  if (!(params.beamwidth_rad > 0.0) || params.latency_ns < 0 || !(params.noise_db >= 0.0)) {
    throw std::invalid_argument("beam model: beamwidth > 0, latency >= 0, noise >= 0");
  }
}

double BeamModel::gain_db(double off_axis_rad) const noexcept {
  const double x = off_axis_rad / params_.beamwidth_rad;
  double gain_db = -12.0 * x * x;
  if (params_.pattern == BeamPattern::kAiry) {
    const double u = 2.0 * kAiryHalfPowerU * x;
    const double amplitude = u < 1e-6 ? 1.0 : 2.0 * std::cyl_bessel_j(1.0, u) / u;
    gain_db = 10.0 * std::log10(std::max(amplitude * amplitude, 1e-30));
  }
  return std::max(gain_db, params_.floor_db);
}

double BeamModel::loss_db(const Vec3& boresight) const noexcept {
  return -gain_db(great_circle_rad(boresight, beacon_));
}

ReceiverMeasurement BeamModel::measure(std::int64_t t_ns, const Vec3& boresight) noexcept {
  const double level_dbm = params_.peak_dbm - fade_db_ - loss_db(boresight) + noise_(rng_);
  taken_[head_] = {t_ns, level_dbm, !lock_lost_ && level_dbm >= params_.lock_threshold_dbm};
  head_ = (head_ + 1) % kDelayLine;
  size_ = std::min(size_ + 1, kDelayLine);
  // The newest level taken at or before t − latency.
  for (std::size_t k = 0; k < size_; ++k) {
    const Taken& taken = taken_[(head_ + kDelayLine - 1 - k) % kDelayLine];
    if (taken.t_ns <= t_ns - params_.latency_ns) {
      ReceiverMeasurement m;
      m.received_ns = t_ns;
      m.level_dbm = taken.level_dbm;
      m.locked = taken.locked;
      m.level_valid = taken.locked;
      m.cn0_dbhz = params_.cn0_at_peak_dbhz + (taken.level_dbm - params_.peak_dbm);
      return m;
    }
  }
  return {};
}

}  // namespace zenith::ctl::tracking
