// The ACU's safety supervision: evaluated once per 10 ms cycle from plain inputs,
// it detects faults, latches them and decides the reaction (none < hold < quick stop < disable).
// Pure logic: no I/O; step(), fault_reset() and the accessors never allocate or throw.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace zenith::ctl {

inline constexpr int kSupervisedLegs = 3;   ///< drives and encoders, one of each per leg
inline constexpr int kSupervisedNodes = 6;  ///< CANopen nodes (heartbeat, EMCY)

/// Ordered by severity; the most severe active one wins.
enum class Reaction : std::uint8_t { kNone, kHold, kQuickStop, kDisable };

enum class FaultCode : std::uint8_t {
  kEncoderFramesMissing,   ///< hold: a leg's encoder frames missing for N cycles
  kEncoderLost,            ///< quick stop: ... and still missing M cycles later
  kHeartbeatLost,          ///< quick stop: a node's heartbeat consumer timed out
  kDriveFault,             ///< disable: a drive in fault (reaction) state
  kEmcyError,              ///< disable: an EMCY with a non-zero error code
  kBetaAlphaInconsistent,  ///< quick stop: β and α pointing estimates disagree (debounced)
  kFollowingError,         ///< quick stop: a drive's following error beyond the threshold
  kCommandLimited,         ///< hold: target held by workspace/joint limits for more than K cycles
};
inline constexpr int kFaultCount = 8;

std::string_view to_string(FaultCode code) noexcept;
std::string_view to_string(Reaction reaction) noexcept;
Reaction reaction_of(FaultCode code) noexcept;
constexpr std::uint32_t fault_bit(FaultCode code) noexcept {
  return std::uint32_t{1} << static_cast<unsigned>(code);
}

/// A drive's CiA 402 state as the supervision needs it (the caller maps canopen::DriveState:
/// kFaultReactionActive, kFault and kInvalid → kFault; kUnknown → kUnknown; others → kHealthy).
enum class DriveHealth : std::uint8_t { kUnknown, kHealthy, kFault };

struct SupervisionConfig {
  int encoder_missing_hold_cycles = 3;        ///< N: consecutive cycles without a frame → hold
  int encoder_missing_quick_stop_cycles = 5;  ///< M: further cycles → quick stop
  double beta_alpha_threshold_rad = 0.5 * 3.14159265358979323846 / 180.0;
  int beta_alpha_debounce_cycles = 3;           ///< consecutive cycles beyond the threshold
  double following_error_threshold_rad = 0.02;  ///< under the drives' own 8192 pu window
  int following_error_debounce_cycles = 2;
  int command_limited_cycles = 100;  ///< K: fault when held for more than K consecutive cycles
};

/// Empty when every field is in its range (supervision_params.hpp, the ranges a file is held
/// to), otherwise the first that is not ("beta_alpha_threshold_deg: expected a number ...").
std::string check(const SupervisionConfig& config);

/// One cycle's view of the ACU, all plain values.
struct SupervisionInputs {
  std::int64_t t_ns = 0;                              ///< this cycle's time (SYNC, bus clock)
  std::array<bool, kSupervisedLegs> encoder_frame{};  ///< a fresh frame arrived this cycle
  std::array<bool, kSupervisedNodes> heartbeat_lost{};
  std::array<DriveHealth, kSupervisedLegs> drive{};
  std::array<std::uint16_t, kSupervisedNodes> emcy_error_code{};  ///< latest EMCY, 0 after reset
  /// Angle between the β-based and the α-based pointing estimates; NaN when either is unknown
  /// (not checked, but a reset is refused).
  double beta_alpha_angle_rad = 0.0;
  /// |following error| of each drive; a non-finite value counts as beyond the threshold.
  std::array<double, kSupervisedLegs> following_error_rad{};
  bool target_held_by_limits = false;  ///< the control law held the target (workspace/joints)
  std::array<double, kSupervisedLegs> target_rad{};  ///< the control law's joint targets
};

struct FaultRecord {
  std::int64_t first_cycle = -1;  ///< cycle index of the first detection since the last reset
  std::int64_t first_t_ns = 0;
  std::uint8_t sources = 0;  ///< legs (bit i) or nodes (bit slot) that raised it; 0 if global
};

/// Names of the faults in a mask, in code order.
struct FaultNames {
  std::array<std::string_view, kFaultCount> names{};
  int count = 0;
};
FaultNames fault_names(std::uint32_t mask) noexcept;

enum class ResetOutcome : std::uint8_t {
  kAccepted,
  kNoInputs,        ///< step() never ran
  kEncoderMissing,  ///< a leg had no encoder frame in the last cycle
  kHeartbeatLost,
  kDriveStateUnknown,  ///< a drive has not reported a state
  kDriveFault,
  kEmcyActive,
  kBetaAlphaUnknown,  ///< no consistency estimate in the last cycle
  kBetaAlphaInconsistent,
  kFollowingError,
  kTargetHeldByLimits,
};
std::string_view to_string(ResetOutcome outcome) noexcept;

class Supervisor {
 public:
  /// Throws std::invalid_argument when check(config) is not empty.
  explicit Supervisor(const SupervisionConfig& config = {});

  /// Evaluates one cycle; returns the reaction now in force.
  Reaction step(const SupervisionInputs& in) noexcept;
  /// Clears the latched faults if the last cycle's inputs were all healthy; otherwise keeps
  /// them and says the first reason found.
  ResetOutcome fault_reset() noexcept;

  Reaction reaction() const noexcept { return reaction_; }
  std::uint32_t active_faults() const noexcept { return latched_; }
  bool active(FaultCode code) const noexcept { return (latched_ & fault_bit(code)) != 0; }
  FaultNames active_fault_names() const noexcept { return fault_names(latched_); }
  const FaultRecord& record(FaultCode code) const noexcept {
    return records_[static_cast<unsigned>(code)];
  }
  /// Targets to send: the control law's while the reaction is none, otherwise those of the
  /// last cycle with no fault and every encoder frame present (frozen).
  const std::array<double, kSupervisedLegs>& commanded_targets() const noexcept {
    return commanded_;
  }
  std::int64_t cycles() const noexcept { return cycle_; }
  const SupervisionConfig& config() const noexcept { return config_; }

 private:
  void raise(FaultCode code, std::uint8_t sources, std::int64_t t_ns) noexcept;

  SupervisionConfig config_;
  SupervisionInputs last_{};
  std::int64_t cycle_ = 0;
  std::uint32_t latched_ = 0;
  Reaction reaction_ = Reaction::kNone;
  std::array<FaultRecord, kFaultCount> records_{};
  std::array<int, kSupervisedLegs> encoder_missing_{};
  std::array<int, kSupervisedLegs> following_over_{};
  int beta_alpha_over_ = 0;
  int limited_ = 0;
  bool have_valid_targets_ = false;
  std::array<double, kSupervisedLegs> valid_targets_{};
  std::array<double, kSupervisedLegs> commanded_{};
};

}  // namespace zenith::ctl
