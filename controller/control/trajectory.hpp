// The active reference of the control law: hold, point-to, stow or program track, each
// evaluated at a bus time. Building one may allocate (a program track owns its table); evaluating
// one never does.
#pragma once

#include <cstdint>
#include <string_view>
#include <variant>

#include "controller/control/program_track.hpp"
#include "controller/control/slew_profile.hpp"

namespace zenith::ctl {

enum class TrajectoryKind { kHold, kPointTo, kStow, kProgramTrack };

std::string_view to_string(TrajectoryKind kind) noexcept;

/// Stay on one boresight.
struct HoldTrajectory {
  Vec3 boresight = Vec3::UnitZ();
  ReferenceSample evaluate(std::int64_t) const noexcept {
    ReferenceSample out;  // (Eigen's `{}` would leave the rates uninitialised)
    out.boresight = boresight;
    return out;
  }
};

/// A program track, optionally preceded by an acquisition slew onto the track.
///
/// The slew goes from where the antenna was commanded when the track was accepted to the point
/// the track will have reached when the slew ends (a fixed point, found by iteration), so the
/// position is continuous where the slew hands over; the velocity steps there from zero to the
/// track's, which the joint limiter absorbs. A track accepted close to its own pointing has no
/// acquisition.
class TrackTrajectory {
 public:
  TrackTrajectory() = default;
  TrackTrajectory(ProgramTrack track, const Vec3& from, const TrajectoryLimits& limits,
                  std::int64_t now_ns);

  ReferenceSample evaluate(std::int64_t t_ns) const noexcept;

  const ProgramTrack& track() const noexcept { return track_; }
  bool has_acquisition() const noexcept { return has_acquisition_; }
  const GreatCircleSlew& acquisition() const noexcept { return acquisition_; }

 private:
  ProgramTrack track_;
  GreatCircleSlew acquisition_;
  bool has_acquisition_ = false;
};

class Trajectory {
 public:
  /// Holds zenith until told otherwise.
  Trajectory() = default;

  static Trajectory hold(const Vec3& boresight);
  static Trajectory point_to(const Vec3& from, const Vec3& to, const TrajectoryLimits& limits,
                             std::int64_t now_ns);
  static Trajectory stow(const Vec3& from, const Vec3& stow, const TrajectoryLimits& limits,
                         std::int64_t now_ns);
  static Trajectory program_track(ProgramTrack track, const Vec3& from,
                                  const TrajectoryLimits& limits, std::int64_t now_ns);

  ReferenceSample evaluate(std::int64_t t_ns) const noexcept;
  TrajectoryKind kind() const noexcept { return kind_; }
  /// True once the trajectory only holds (slew arrived, track ended).
  bool finished(std::int64_t t_ns) const noexcept;

 private:
  TrajectoryKind kind_ = TrajectoryKind::kHold;
  std::variant<HoldTrajectory, GreatCircleSlew, TrackTrajectory> impl_;
};

}  // namespace zenith::ctl
