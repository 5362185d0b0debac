#include "controller/supervision/supervisor.hpp"

#include "controller/supervision/supervision_params.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "controller/mutation/mutant.hpp"

namespace zenith::ctl {
namespace {

constexpr std::array<std::string_view, kFaultCount> kFaultNames = {
    "encoder_frames_missing",  "encoder_lost",    "heartbeat_lost", "drive_fault", "emcy_error",
    "beta_alpha_inconsistent", "following_error", "command_limited"};

constexpr std::array<Reaction, kFaultCount> kReactions = {
    Reaction::kHold,    Reaction::kQuickStop, Reaction::kQuickStop, Reaction::kDisable,
    Reaction::kDisable, Reaction::kQuickStop, Reaction::kQuickStop, Reaction::kHold};

template <std::size_t N>
std::uint8_t mask_of(const std::array<bool, N>& flags) noexcept {
  std::uint8_t mask = 0;
  for (std::size_t i = 0; i < N; ++i)
    if (flags[i]) mask = std::uint8_t(mask | (1u << i));
  return mask;
}

bool over(double value, double threshold) noexcept {
  return !std::isfinite(value) || std::fabs(value) > threshold;
}

}  // namespace

std::string_view to_string(FaultCode code) noexcept {
  const auto i = static_cast<unsigned>(code);
  return i < kFaultNames.size() ? kFaultNames[i] : std::string_view("unknown");
}

std::string_view to_string(Reaction reaction) noexcept {
  switch (reaction) {
    case Reaction::kNone:
      return "none";
    case Reaction::kHold:
      return "hold";
    case Reaction::kQuickStop:
      return "quick_stop";
    case Reaction::kDisable:
      return "disable";
  }
  return "unknown";
}

std::string_view to_string(ResetOutcome outcome) noexcept {
  switch (outcome) {
    case ResetOutcome::kAccepted:
      return "accepted";
    case ResetOutcome::kNoInputs:
      return "no inputs yet";
    case ResetOutcome::kEncoderMissing:
      return "encoder frame missing";
    case ResetOutcome::kHeartbeatLost:
      return "heartbeat lost";
    case ResetOutcome::kDriveStateUnknown:
      return "drive state unknown";
    case ResetOutcome::kDriveFault:
      return "drive in fault";
    case ResetOutcome::kEmcyActive:
      return "EMCY error active";
    case ResetOutcome::kBetaAlphaUnknown:
      return "beta/alpha consistency unknown";
    case ResetOutcome::kBetaAlphaInconsistent:
      return "beta inconsistent with alpha";
    case ResetOutcome::kFollowingError:
      return "following error too large";
    case ResetOutcome::kTargetHeldByLimits:
      return "target held by limits";
  }
  return "unknown";
}

Reaction reaction_of(FaultCode code) noexcept {
  const auto i = static_cast<unsigned>(code);
  return i < kReactions.size() ? kReactions[i] : Reaction::kDisable;
}

FaultNames fault_names(std::uint32_t mask) noexcept {
  FaultNames out;
  for (int i = 0; i < kFaultCount; ++i)
    if (mask & (1u << i)) out.names[static_cast<unsigned>(out.count++)] = kFaultNames[unsigned(i)];
  return out;
}

std::string check(const SupervisionConfig& c) {
  return params::check_ranges(params::supervision_params(), c, "");
}

Supervisor::Supervisor(const SupervisionConfig& config) : config_(config) {
  if (const auto error = check(config); !error.empty())
    throw std::invalid_argument("SupervisionConfig: " + std::string(error));
}

void Supervisor::raise(FaultCode code, std::uint8_t sources, std::int64_t t_ns) noexcept {
  auto& rec = records_[static_cast<unsigned>(code)];
  if (!(latched_ & fault_bit(code))) {
    latched_ |= fault_bit(code);
    rec.first_cycle = cycle_;
    rec.first_t_ns = t_ns;
  }
  rec.sources |= sources;
}

Reaction Supervisor::step(const SupervisionInputs& in) noexcept {
  ++cycle_;
  last_ = in;
  const auto& c = config_;

  std::uint8_t missing = 0, lost = 0, following = 0;
  for (int i = 0; i < kSupervisedLegs; ++i) {
    const auto u = static_cast<unsigned>(i);
    encoder_missing_[u] = in.encoder_frame[u] ? 0 : encoder_missing_[u] + 1;
    if (encoder_missing_[u] >= c.encoder_missing_hold_cycles) missing |= std::uint8_t(1u << i);
    if (encoder_missing_[u] >= c.encoder_missing_hold_cycles + c.encoder_missing_quick_stop_cycles)
      lost |= std::uint8_t(1u << i);
    following_over_[u] = over(in.following_error_rad[u], c.following_error_threshold_rad)
                             ? following_over_[u] + 1
                             : 0;
    if (following_over_[u] >= c.following_error_debounce_cycles) following |= std::uint8_t(1u << i);
  }
  if (mutant_active(Mutant::kEncoderTimeoutIgnored)) missing = lost = 0;
  if (missing) raise(FaultCode::kEncoderFramesMissing, missing, in.t_ns);
  if (lost) raise(FaultCode::kEncoderLost, lost, in.t_ns);
  if (following) raise(FaultCode::kFollowingError, following, in.t_ns);

  if (const auto hb = mask_of(in.heartbeat_lost)) raise(FaultCode::kHeartbeatLost, hb, in.t_ns);

  std::uint8_t drive_fault = 0, emcy = 0;
  for (unsigned i = 0; i < kSupervisedLegs; ++i)
    if (in.drive[i] == DriveHealth::kFault) drive_fault |= std::uint8_t(1u << i);
  for (unsigned i = 0; i < kSupervisedNodes; ++i)
    if (in.emcy_error_code[i] != 0) emcy |= std::uint8_t(1u << i);
  if (drive_fault) raise(FaultCode::kDriveFault, drive_fault, in.t_ns);
  if (emcy) raise(FaultCode::kEmcyError, emcy, in.t_ns);

  // NaN: no estimate this cycle; the debounce neither advances nor restarts.
  if (std::isfinite(in.beta_alpha_angle_rad))
    beta_alpha_over_ =
        std::fabs(in.beta_alpha_angle_rad) > c.beta_alpha_threshold_rad ? beta_alpha_over_ + 1 : 0;
  if (beta_alpha_over_ >= c.beta_alpha_debounce_cycles)
    raise(FaultCode::kBetaAlphaInconsistent, 0, in.t_ns);

  limited_ = in.target_held_by_limits ? limited_ + 1 : 0;
  if (limited_ > c.command_limited_cycles) raise(FaultCode::kCommandLimited, 0, in.t_ns);

  reaction_ = Reaction::kNone;
  for (int i = 0; i < kFaultCount; ++i)
    if ((latched_ & (1u << i)) && kReactions[unsigned(i)] > reaction_)
      reaction_ = kReactions[unsigned(i)];

  const bool all_frames = in.encoder_frame[0] && in.encoder_frame[1] && in.encoder_frame[2];
  if (reaction_ == Reaction::kNone && (all_frames || !have_valid_targets_)) {
    valid_targets_ = in.target_rad;
    have_valid_targets_ = have_valid_targets_ || all_frames;
  }
  commanded_ = reaction_ == Reaction::kNone ? in.target_rad : valid_targets_;
  return reaction_;
}

ResetOutcome Supervisor::fault_reset() noexcept {
  if (cycle_ == 0) return ResetOutcome::kNoInputs;
  const auto& in = last_;
  for (unsigned i = 0; i < kSupervisedLegs; ++i)
    if (!in.encoder_frame[i]) return ResetOutcome::kEncoderMissing;
  for (unsigned i = 0; i < kSupervisedNodes; ++i)
    if (in.heartbeat_lost[i]) return ResetOutcome::kHeartbeatLost;
  for (unsigned i = 0; i < kSupervisedLegs; ++i) {
    if (in.drive[i] == DriveHealth::kUnknown) return ResetOutcome::kDriveStateUnknown;
    if (in.drive[i] == DriveHealth::kFault) return ResetOutcome::kDriveFault;
  }
  for (unsigned i = 0; i < kSupervisedNodes; ++i)
    if (in.emcy_error_code[i] != 0) return ResetOutcome::kEmcyActive;
  if (!std::isfinite(in.beta_alpha_angle_rad)) return ResetOutcome::kBetaAlphaUnknown;
  if (beta_alpha_over_ > 0) return ResetOutcome::kBetaAlphaInconsistent;
  for (unsigned i = 0; i < kSupervisedLegs; ++i)
    if (over(in.following_error_rad[i], config_.following_error_threshold_rad))
      return ResetOutcome::kFollowingError;
  if (in.target_held_by_limits) return ResetOutcome::kTargetHeldByLimits;

  latched_ = 0;
  reaction_ = Reaction::kNone;
  records_ = {};
  beta_alpha_over_ = 0;
  limited_ = 0;
  return ResetOutcome::kAccepted;
}

}  // namespace zenith::ctl
