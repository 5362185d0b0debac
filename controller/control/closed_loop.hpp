// The control law closed around the simple mount model, cycle by cycle, as the ACU's 10 ms loop
// runs it around the real plant: SYNC → read → step() → targets. For tests, tuning and the
// benchmark; pointing error here is the bench's figure (DESIGN.md §7): great-circle angle between
// the true boresight and the commanded one at the same instant.
#pragma once

#include <cstdint>

#include "controller/control/control_law.hpp"
#include "controller/control/simple_mount_model.hpp"

namespace zenith::ctl {

struct TrackingStats {
  std::size_t cycles = 0;
  double sum_square_error_rad2 = 0.0;  ///< truth vs commanded
  double max_error_rad = 0.0;
  double sum_square_estimate_error_rad2 = 0.0;  ///< β estimate vs truth
  std::size_t target_limited_cycles = 0;
  std::size_t estimate_invalid_cycles = 0;
  std::size_t integrator_clamped_cycles = 0;
  /// Limit-cycle watch: direction reversals of the drive targets (summed over the joints, steps
  /// under 1e-9 rad ignored) and the largest peak-to-peak excursion of one joint's target.
  std::size_t target_reversals = 0;
  double target_span_rad = 0.0;
  /// Joint acceleration of the targets (second difference over the cycle), RMS over joints.
  double sum_square_target_accel_rad2_s4 = 0.0;
  std::size_t target_accel_samples = 0;

  double rms_error_rad() const noexcept;
  double rms_estimate_error_rad() const noexcept;
  double rms_target_accel_rad_s2() const noexcept;
  void add(double error_rad, double estimate_error_rad, const ControlOutputs& outputs) noexcept;

 private:
  JointAngles last_target_rad_{};
  JointAngles last_step_rad_{};
  std::array<int, 3> last_direction_{};
  JointAngles min_target_rad_{};
  JointAngles max_target_rad_{};
};

/// Faults applied to what the control law receives (not to the model).
struct ReadingFaults {
  std::array<bool, 3> beta_invalid{};  ///< the leg's sample arrives flagged invalid
  bool beta_frozen = false;            ///< no new β arrive (the last ones age)
};

class ClosedLoop {
 public:
  /// Starts at rest at `start_ns` with the drives where the IK puts `start_boresight` (mount
  /// frame), and the control law reset on the first readings.
  ClosedLoop(const ControlConfig& control, const SimpleMountModelParams& model,
             const Vec3& start_boresight, std::int64_t start_ns);

  /// A command at the current time, in the operational state.
  ValidationResult command(const Command& command);

  /// One cycle; returns the control law's outputs. Never allocates.
  const ControlOutputs& cycle() noexcept;

  /// Cycles until `end_ns`, adding cycles at or after `stats_from_ns` to `stats`.
  void run_until(std::int64_t end_ns, TrackingStats* stats = nullptr,
                 std::int64_t stats_from_ns = 0) noexcept;

  void set_faults(const ReadingFaults& faults) noexcept { faults_ = faults; }

  std::int64_t now_ns() const noexcept { return next_sync_ns_ - cycle_ns_; }
  double last_error_rad() const noexcept { return last_error_rad_; }
  const ControlOutputs& outputs() const noexcept { return outputs_; }
  ControlLaw& law() noexcept { return law_; }
  SimpleMountModel& model() noexcept { return model_; }

 private:
  ControlLaw law_;
  SimpleMountModel model_;
  ControlOutputs outputs_;
  ReadingFaults faults_{};
  BetaSamples frozen_beta_{};
  std::int64_t cycle_ns_;
  std::int64_t next_sync_ns_;
  double last_error_rad_ = 0.0;
  double last_estimate_error_rad_ = 0.0;
};

}  // namespace zenith::ctl
