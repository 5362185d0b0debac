#include "controller/control/simple_mount_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "controller/kinematics/estimator.hpp"

namespace zenith::ctl {
namespace {

double seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

}  // namespace

SimpleMountModel::SimpleMountModel(const SimpleMountModelParams& p)
    : params_(p),
      omega_rad_s_(kTwoPi * p.drive.bandwidth_hz),
      lsb_rad_(p.beta_resolution_bits > 0 ? kTwoPi / std::ldexp(1.0, p.beta_resolution_bits) : 0.0),
      rng_(p.seed),
      noise_(0.0, 1.0) {
  if (!(p.drive.bandwidth_hz > 0.0) || !(p.drive.damping > 0.0) || p.beta_period_ns <= 0 ||
      p.cycle_ns <= 0 || p.substep_ns <= 0 || p.beta_latency_ns < 0 ||
      p.beta_latency_ns >= p.beta_period_ns || p.beta_resolution_bits < 0 ||
      p.beta_resolution_bits > 30 || !(p.drive.backlash_rad >= 0.0)) {
    throw std::invalid_argument("SimpleMountModelParams: out of range");
  }
}

void SimpleMountModel::reset(const JointAngles& drive_rad, std::int64_t t_ns) noexcept {
  t_ns_ = t_ns;
  drive_rad_ = drive_rad;
  drive_rate_rad_s_ = {};
  play_rad_ = drive_rad;
  segment_from_rad_ = segment_to_rad_ = pending_target_rad_ = drive_rad;
  segment_start_ns_ = t_ns;
  for (int leg = 0; leg < 3; ++leg) {
    // First sample at or after t on this encoder's clock.
    const double period = static_cast<double>(params_.beta_period_ns) *
                          (1.0 + 1e-6 * params_.beta_clock_drift_ppm[leg]);
    auto index = static_cast<std::int64_t>(
        std::ceil(static_cast<double>(t_ns - params_.beta_phase_ns[leg]) / period));
    while (sample_time_ns(leg, index) < t_ns) ++index;
    while (sample_time_ns(leg, index - 1) >= t_ns) --index;
    next_sample_index_[leg] = index;
    in_flight_[leg] = BetaSample{};
    delivered_[leg] = BetaSample{};
  }
}

std::int64_t SimpleMountModel::sample_time_ns(int leg, std::int64_t index) const noexcept {
  const double period = static_cast<double>(params_.beta_period_ns) *
                        (1.0 + 1e-6 * params_.beta_clock_drift_ppm[leg]);
  return params_.beta_phase_ns[leg] +
         static_cast<std::int64_t>(std::llround(static_cast<double>(index) * period));
}

JointAngles SimpleMountModel::joint_rad() const noexcept {
  JointAngles out{};
  for (int j = 0; j < 3; ++j) out[j] = play_rad_[j] + params_.drive_zero_offset_rad[j];
  return out;
}

Vec3 SimpleMountModel::true_boresight() const noexcept {
  PointingEstimate truth;
  estimate_pointing(params_.geometry, joint_rad(), truth);
  return truth.boresight;
}

void SimpleMountModel::integrate(std::int64_t h_ns) noexcept {
  const double h = seconds(h_ns);
  const double T = seconds(params_.cycle_ns);
  const double w = omega_rad_s_, z = params_.drive.damping,
               kff = params_.drive.velocity_feedforward;
  const double t0 = seconds(t_ns_ - segment_start_ns_);
  for (int j = 0; j < 3; ++j) {
    const double r0 = segment_from_rad_[j], slope = (segment_to_rad_[j] - r0) / T;
    // Interpolated target and its rate; after the segment the last target is held. (The end
    // point itself belongs to the segment: RK4 evaluates the rate there.)
    auto target = [&](double t) { return t <= T ? r0 + slope * t : segment_to_rad_[j]; };
    auto target_rate = [&](double t) { return t <= T ? slope : 0.0; };
    auto accel = [&](double t, double x, double v) {
      return w * w * (target(t) - x) + 2.0 * z * w * (kff * target_rate(t) - v);
    };
    const double x = drive_rad_[j], v = drive_rate_rad_s_[j];
    const double k1x = v, k1v = accel(t0, x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = accel(t0 + 0.5 * h, x + 0.5 * h * k1x, k2x);
    const double k3x = v + 0.5 * h * k2v, k3v = accel(t0 + 0.5 * h, x + 0.5 * h * k2x, k3x);
    const double k4x = v + h * k3v, k4v = accel(t0 + h, x + h * k3x, k4x);
    drive_rad_[j] = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    drive_rate_rad_s_[j] = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    // Play operator: the joint side moves only when the motor side pushes on a flank.
    const double half_gap = 0.5 * params_.drive.backlash_rad;
    play_rad_[j] = std::clamp(play_rad_[j], drive_rad_[j] - half_gap, drive_rad_[j] + half_gap);
  }
  t_ns_ += h_ns;
}

void SimpleMountModel::take_sample(int leg) noexcept {
  double beta = play_rad_[leg] + params_.drive_zero_offset_rad[leg] + params_.beta_offset_rad[leg];
  if (params_.beta_noise_rad > 0.0) beta += params_.beta_noise_rad * noise_(rng_);
  if (lsb_rad_ > 0.0) {
    // Single-turn count, decoded at the centre of the count, signed around zero.
    const double counts_per_rev = std::ldexp(1.0, params_.beta_resolution_bits);
    double counts = std::floor(beta / lsb_rad_);
    counts -= counts_per_rev * std::floor(counts / counts_per_rev);
    beta = (counts + 0.5) * lsb_rad_;
    if (beta > kPi) beta -= kTwoPi;
  }
  in_flight_[leg] = BetaSample{beta, t_ns_ + params_.beta_latency_ns, true};
  ++next_sample_index_[leg];
}

MountReadings SimpleMountModel::sync(std::int64_t t_ns) noexcept {
  while (t_ns_ < t_ns) {
    std::int64_t next = std::min(t_ns, t_ns_ + params_.substep_ns);
    for (int leg = 0; leg < 3; ++leg) {
      next = std::min(next, sample_time_ns(leg, next_sample_index_[leg]));
    }
    if (next > t_ns_) integrate(next - t_ns_);
    for (int leg = 0; leg < 3; ++leg) {
      if (in_flight_[leg].valid && in_flight_[leg].receive_ns <= t_ns_) {
        delivered_[leg] = in_flight_[leg];
        in_flight_[leg].valid = false;
      }
      if (sample_time_ns(leg, next_sample_index_[leg]) <= t_ns_) take_sample(leg);
    }
  }
  for (int leg = 0; leg < 3; ++leg) {
    if (in_flight_[leg].valid && in_flight_[leg].receive_ns <= t_ns_) {
      delivered_[leg] = in_flight_[leg];
      in_flight_[leg].valid = false;
    }
  }
  // The drives latch the target of the last cycle and interpolate towards it from the previous.
  segment_from_rad_ = segment_to_rad_;
  segment_to_rad_ = pending_target_rad_;
  segment_start_ns_ = t_ns_;
  MountReadings out;
  out.sync_ns = t_ns_;
  out.alpha_actual_rad = drive_rad_;
  out.beta = delivered_;
  return out;
}

}  // namespace zenith::ctl
