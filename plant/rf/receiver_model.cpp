// The receiver's per-step history and its detector window (see the header and docs/plant-rf.md).
#include "plant/rf/receiver_model.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace zenith::plant::rf {
namespace {

constexpr std::int64_t kNsPerMs = 1'000'000;
constexpr std::uint64_t kScintillationStream = 1;
constexpr std::uint64_t kNoiseStream = 2;

double from_db(double db) noexcept { return std::pow(10.0, db / 10.0); }

}  // namespace

ReceiverModel::ReceiverModel(const RfConfig& config, std::uint64_t seed, std::int64_t step_ns)
    : params_(config.receiver),
      antenna_(config.antenna),
      beacon_(config.beacon),
      scintillation_(config.receiver.scintillation_sigma_db,
                     config.receiver.scintillation_corner_hz,
                     stream_seed(seed, kScintillationStream)),
      noise_rng_(stream_seed(seed, kNoiseStream)),
      cn0_ref_ratio_(from_db(config.receiver.cn0_dbhz)),
      step_ns_(std::max<std::int64_t>(step_ns, 1)),
      averaging_ns_(
          std::clamp(config.receiver.averaging_time_ms, std::int64_t{1}, kMaxAveragingTimeMs) *
          kNsPerMs),
      latency_ns_(std::clamp(config.receiver.latency_ms, std::int64_t{0}, kMaxLatencyMs) *
                  kNsPerMs),
      lock_threshold_dbhz_(config.receiver.lock_threshold_dbhz) {
  const std::int64_t span_ns = (kMaxAveragingTimeMs + kMaxLatencyMs) * kNsPerMs;
  ring_.resize(static_cast<std::size_t>(span_ns / step_ns_ + 4));
}

double ReceiverModel::level_sigma_db(double cn0_dbhz, double averaging_s) noexcept {
  return 10.0 / std::numbers::ln10 * std::sqrt(2.0 / (from_db(cn0_dbhz) * averaging_s));
}

void ReceiverModel::set_averaging_time_ms(std::int64_t ms) noexcept {
  averaging_ns_ = std::clamp(ms, std::int64_t{1}, kMaxAveragingTimeMs) * kNsPerMs;
}

void ReceiverModel::set_fade(std::int64_t start_ns, double depth_db,
                             std::int64_t ramp_ns) noexcept {
  fade_from_db_ = fade_at(start_ns);
  fade_to_db_ = depth_db;
  fade_start_ns_ = start_ns;
  fade_ramp_ns_ = std::max<std::int64_t>(ramp_ns, 0);
}

double ReceiverModel::fade_at(std::int64_t t_ns) const noexcept {
  if (t_ns <= fade_start_ns_) return fade_from_db_;
  if (t_ns >= fade_start_ns_ + fade_ramp_ns_) return fade_to_db_;
  const double w = static_cast<double>(t_ns - fade_start_ns_) / static_cast<double>(fade_ramp_ns_);
  return fade_from_db_ + w * (fade_to_db_ - fade_from_db_);
}

void ReceiverModel::set_interference_db(double level_db) noexcept {
  interference_rel_ = std::isfinite(level_db) ? from_db(level_db) : 0.0;
}

void ReceiverModel::update(std::int64_t t_ns, const Eigen::Vector3d& boresight_site) noexcept {
  if (size_ > 0 && t_ns <= back(0).t_ns) return;
  const double dt_s = static_cast<double>(size_ > 0 ? t_ns - back(0).t_ns : step_ns_) * 1e-9;
  const Eigen::Vector3d beacon = beacon_.direction_site(t_ns);
  const double off_axis =
      std::atan2(beacon.cross(boresight_site).norm(), beacon.dot(boresight_site));
  const double gain_db = antenna_.gain_db(off_axis);
  const double fade_db = fade_at(t_ns);
  const double scint_db = scintillation_.step(dt_s);
  const double level_rel_db = gain_db - fade_db - blockage_db_ + scint_db;
  // Rain adds its sky noise; an interferer counts as noise spread over the detector's band.
  const double rain_noise =
      1.0 + kRainTemperatureK / params_.system_noise_k * (1.0 - from_db(-std::max(fade_db, 0.0)));
  const double n0_rel = rain_noise + interference_rel_ * cn0_ref_ratio_ / params_.if_bandwidth_hz;
  const double cn0_dbhz = params_.cn0_dbhz + level_rel_db - 10.0 * std::log10(n0_rel);
  update_lock(t_ns, cn0_dbhz);

  Sample s;
  s.t_ns = t_ns;
  s.dt_s = dt_s;
  s.amplitude = std::pow(10.0, level_rel_db / 20.0);
  // The mean of white noise of density N0 / 2 over dt, relative to the carrier's amplitude.
  s.noise = noise_rng_.normal() * std::sqrt(n0_rel / (2.0 * cn0_ref_ratio_ * dt_s));
  s.n0_rel = n0_rel;
  s.interference_rel = interference_rel_;
  s.locked = locked_;
  push(s);

  truth_ = {t_ns,
            beacon,
            off_axis,
            gain_db,
            fade_db,
            blockage_db_,
            scint_db,
            params_.beacon_level_dbm + level_rel_db,
            cn0_dbhz,
            locked_,
            interference_rel_ * cn0_ref_ratio_ > params_.if_bandwidth_hz};
}

void ReceiverModel::update_lock(std::int64_t t_ns, double cn0_dbhz) noexcept {
  if (forced_unlock_ || (locked_ && cn0_dbhz < lock_threshold_dbhz_)) {
    locked_ = false;
    acquiring_ = false;
    return;
  }
  if (locked_) return;
  if (cn0_dbhz < lock_threshold_dbhz_ + params_.lock_hysteresis_db) {
    acquiring_ = false;
    return;
  }
  if (!acquiring_) {
    acquiring_ = true;
    acquiring_since_ns_ = t_ns;
  }
  locked_ = t_ns - acquiring_since_ns_ >= params_.reacquisition_ms * kNsPerMs;
}

void ReceiverModel::push(const Sample& s) noexcept {
  head_ = size_ == 0 ? 0 : (head_ + 1) % ring_.size();
  ring_[head_] = s;
  if (size_ < ring_.size()) ++size_;
}

const ReceiverModel::Sample& ReceiverModel::back(std::size_t k) const noexcept {
  return ring_[(head_ + ring_.size() - k) % ring_.size()];
}

canopen::ReceiverReading ReceiverModel::reading_at(std::int64_t transmit_ns) noexcept {
  const std::int64_t end_ns = transmit_ns - latency_ns_;
  std::size_t k = 0;
  while (k < size_ && back(k).t_ns > end_ns) ++k;
  if (k == size_) return {};
  const bool locked = back(k).locked;
  // The window (end − T, end]: each sample stands for (t − dt, t].
  const std::int64_t start_ns = end_ns - averaging_ns_;
  double span = 0.0, amplitude = 0.0, power = 0.0, n0 = 0.0, interference = 0.0;
  bool all_locked = true;
  bool covered = false;
  for (; k < size_ && back(k).t_ns > start_ns; ++k) {
    const Sample& s = back(k);
    span += s.dt_s;
    amplitude += s.dt_s * (s.amplitude + s.noise);
    power += s.dt_s * s.amplitude * s.amplitude;
    n0 += s.dt_s * s.n0_rel;
    interference += s.dt_s * s.interference_rel;
    all_locked = all_locked && s.locked;
    covered = static_cast<double>(s.t_ns - start_ns) * 1e-9 <= s.dt_s * (1.0 + 1e-9);
  }
  amplitude /= span;
  power /= span;
  n0 /= span;
  interference /= span;
  canopen::ReceiverReading r;
  r.locked = locked;
  r.level_valid = locked && all_locked && covered;
  r.interference = interference * cn0_ref_ratio_ > params_.if_bandwidth_hz;
  if (locked) {
    r.level_dbm =
        params_.beacon_level_dbm + 10.0 * std::log10(amplitude * amplitude + interference);
    r.cn0_dbhz = params_.cn0_dbhz + 10.0 * std::log10(power / n0);
  } else {
    // No carrier reference: the detector shows the noise (and interferer) in its band.
    r.level_dbm = params_.beacon_level_dbm - params_.cn0_dbhz +
                  10.0 * std::log10(params_.if_bandwidth_hz * n0);
    r.cn0_dbhz = 0.0;
  }
  return r;
}

}  // namespace zenith::plant::rf
