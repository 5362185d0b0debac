#include "controller/control/trajectory.hpp"

namespace zenith::ctl {
namespace {
// Below this the acquisition would last under a cycle: the joint limiter takes the step.
constexpr double kAcquisitionThresholdRad = 1e-5;
}  // namespace

std::string_view to_string(TrajectoryKind kind) noexcept {
  switch (kind) {
    case TrajectoryKind::kHold:
      return "hold";
    case TrajectoryKind::kPointTo:
      return "point-to";
    case TrajectoryKind::kStow:
      return "stow";
    case TrajectoryKind::kProgramTrack:
      return "program track";
  }
  return "unknown";
}

TrackTrajectory::TrackTrajectory(ProgramTrack track, const Vec3& from,
                                 const TrajectoryLimits& limits, std::int64_t now_ns)
    : track_(std::move(track)) {
  // Fixed point t_meet = now + duration(angle(from, track(t_meet))). The track moves far slower
  // than a slew, so this contracts quickly; a few rounds are plenty.
  std::int64_t meet_ns = now_ns;
  Vec3 meet = track_.evaluate(meet_ns).boresight;
  if (great_circle_rad(from, meet) < kAcquisitionThresholdRad) return;
  for (int round = 0; round < 6; ++round) {
    meet_ns = now_ns + slew_duration_ns(great_circle_rad(from, meet), limits);
    meet = track_.evaluate(meet_ns).boresight;
  }
  acquisition_ = GreatCircleSlew(from, meet, limits, now_ns);
  has_acquisition_ = true;
}

ReferenceSample TrackTrajectory::evaluate(std::int64_t t_ns) const noexcept {
  if (has_acquisition_ && t_ns < acquisition_.end_ns()) return acquisition_.evaluate(t_ns);
  return track_.evaluate(t_ns);
}

Trajectory Trajectory::hold(const Vec3& boresight) {
  Trajectory t;
  t.kind_ = TrajectoryKind::kHold;
  t.impl_ = HoldTrajectory{boresight};
  return t;
}

Trajectory Trajectory::point_to(const Vec3& from, const Vec3& to, const TrajectoryLimits& limits,
                                std::int64_t now_ns) {
  Trajectory t;
  t.kind_ = TrajectoryKind::kPointTo;
  t.impl_ = GreatCircleSlew(from, to, limits, now_ns);
  return t;
}

Trajectory Trajectory::stow(const Vec3& from, const Vec3& stow, const TrajectoryLimits& limits,
                            std::int64_t now_ns) {
  Trajectory t = point_to(from, stow, limits, now_ns);
  t.kind_ = TrajectoryKind::kStow;
  return t;
}

Trajectory Trajectory::program_track(ProgramTrack track, const Vec3& from,
                                     const TrajectoryLimits& limits, std::int64_t now_ns) {
  Trajectory t;
  t.kind_ = TrajectoryKind::kProgramTrack;
  t.impl_ = TrackTrajectory(std::move(track), from, limits, now_ns);
  return t;
}

ReferenceSample Trajectory::evaluate(std::int64_t t_ns) const noexcept {
  return std::visit([t_ns](const auto& impl) { return impl.evaluate(t_ns); }, impl_);
}

bool Trajectory::finished(std::int64_t t_ns) const noexcept {
  if (const auto* slew = std::get_if<GreatCircleSlew>(&impl_)) return t_ns >= slew->end_ns();
  if (const auto* track = std::get_if<TrackTrajectory>(&impl_)) {
    return t_ns >= track->track().end_ns();
  }
  return true;
}

}  // namespace zenith::ctl
