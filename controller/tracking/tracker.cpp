#include "controller/tracking/tracker.hpp"

#include <stdexcept>

namespace zenith::ctl::tracking {
namespace {

// Ten cycles without a TPDO: the receiver's last measurement no longer counts as a signal.
constexpr std::int64_t kStaleNs = 100'000'000;

const TrackingConfig& checked(const TrackingConfig& config) {
  if (std::string problem = validate(config); !problem.empty()) {
    throw std::invalid_argument(problem);
  }
  return config;
}

}  // namespace

std::string_view to_string(TrackingState state) noexcept {
  switch (state) {
    case TrackingState::kProgram:
      return "program";
    case TrackingState::kAcquiring:
      return "acquiring";
    case TrackingState::kTracking:
      return "tracking";
    case TrackingState::kHolding:
      return "holding";
    case TrackingState::kDecaying:
      return "decaying";
    case TrackingState::kSearching:
      return "searching";
  }
  return "program";
}

Tracker::Tracker(const TrackingConfig& config)
    : config_(checked(config)),
      conical_(config_),
      cross_(config_),
      step_track_(config_),
      mode_(config_.mode) {}

void Tracker::reset(std::int64_t sync_ns) noexcept {
  history_.clear();
  last_correction_rad_.setZero();
  last_received_ns_ = 0;
  started_ = false;
  set_mode(config_.mode, sync_ns);
}

void Tracker::set_mode(TrackingMode mode, std::int64_t sync_ns) noexcept {
  mode_ = mode;
  switch (mode) {
    case TrackingMode::kConicalScan:
      conical_.reset(sync_ns, last_correction_rad_);
      break;
    case TrackingMode::kCrossScan:
      cross_.reset(sync_ns, last_correction_rad_);
      break;
    case TrackingMode::kStepTrack:
      step_track_.reset(sync_ns, last_correction_rad_);
      break;
    case TrackingMode::kProgram:
      last_correction_rad_.setZero();
      break;
  }
}

CycleSample Tracker::sample(const TrackerInputs& in) noexcept {
  CycleSample s;
  s.now_ns = in.sync_ns;
  s.dt_s = started_ ? static_cast<double>(in.sync_ns - last_sync_ns_) * 1e-9 : 0.0;
  if (in.boresight_valid) history_.push(in.sync_ns, pointing_error_rad(in.reference, in.boresight));
  const ReceiverMeasurement& rx = in.receiver;
  s.signal =
      rx.locked && rx.level_valid && rx.received_ns != 0 && in.sync_ns - rx.received_ns <= kStaleNs;
  s.fresh = rx.received_ns != last_received_ns_ && rx.received_ns != 0;
  s.level_dbm = rx.level_dbm;
  s.measured_ns = rx.received_ns - config_.receiver_latency_ns;
  if (s.fresh && s.signal) {
    if (const auto position = history_.at(s.measured_ns)) {
      s.position_rad = *position;
      s.usable = true;
    }
  }
  last_received_ns_ = rx.received_ns;
  last_sync_ns_ = in.sync_ns;
  started_ = true;
  return s;
}

void Tracker::step(const TrackerInputs& inputs, TrackerOutputs& out) noexcept {
  const CycleSample s = sample(inputs);
  out.mode = mode_;
  out.level_dbm = inputs.receiver.level_dbm;
  out.locked = inputs.receiver.locked;
  switch (mode_) {
    case TrackingMode::kConicalScan:
      conical_.step(s, out);
      break;
    case TrackingMode::kCrossScan:
      cross_.step(s, out);
      break;
    case TrackingMode::kStepTrack:
      step_track_.step(s, out);
      break;
    case TrackingMode::kProgram:
      out.offset_rad.setZero();
      out.correction_rad.setZero();
      out.estimated_offset_rad.setZero();
      out.state = TrackingState::kProgram;
      out.scan_phase_rad = 0.0;
      out.estimates = 0;
      break;
  }
  last_correction_rad_ = out.correction_rad;
}

}  // namespace zenith::ctl::tracking
