#include "controller/acu/command_decode.hpp"

#include <fmt/format.h>

#include <cmath>

namespace zenith::ctl {
namespace {

DecodedCommand reject(std::string reason) {
  DecodedCommand d;
  d.reason = std::move(reason);
  return d;
}

SitePointing site_deg(double az_deg, double el_deg) {
  return {deg_to_rad(az_deg), deg_to_rad(el_deg)};
}

}  // namespace

const char* command_kind_name(std::uint8_t kind) noexcept {
  switch (kind) {
    case zenith_acu_kCommandHold:
      return "hold";
    case zenith_acu_kCommandPointTo:
      return "point_to";
    case zenith_acu_kCommandStow:
      return "stow";
    case zenith_acu_kCommandProgramTrack:
      return "program_track";
    case zenith_acu_kCommandMode:
      return "mode";
    case zenith_acu_kCommandStop:
      return "stop";
    case zenith_acu_kCommandEnable:
      return "enable";
    case zenith_acu_kCommandFaultReset:
      return "fault_reset";
    case zenith_acu_kCommandTrackingMode:
      return "tracking_mode";
    default:
      return "unknown";
  }
}

namespace {

DecodedCommand decode_tracking_mode(std::uint8_t mode, const CommandContext& ctx,
                                    DecodedCommand& d) {
  if (!ctx.receiver_expected) {
    return reject("kind: a tracking mode needs the tracking receiver (canopen.receiver.expected)");
  }
  if (mode > zenith_acu_kTrackingStep) {
    return reject(
        fmt::format("mode: {} is not a tracking mode (0 program, 1 conical, 2 cross, "
                    "3 step)",
                    mode));
  }
  d.command.action = LoopAction::kTrackingMode;
  d.command.tracking_mode = static_cast<tracking::TrackingMode>(mode);
  d.ok = true;
  return std::move(d);
}

}  // namespace

DecodedCommand decode_command(const zenith_acu_AcuCommand& s, const CommandContext& ctx) {
  if (s.at_ns < 0) return reject(fmt::format("at_ns: {} is negative", s.at_ns));
  DecodedCommand d;
  d.command.seq = s.seq;
  d.command.kind = s.kind;
  d.command.at_ns = s.at_ns;
  Command law_command;
  switch (s.kind) {
    case zenith_acu_kCommandStop:
      d.command.action = LoopAction::kStop;
      d.ok = true;
      return d;
    case zenith_acu_kCommandEnable:
      d.command.action = LoopAction::kEnable;
      d.ok = true;
      return d;
    case zenith_acu_kCommandFaultReset:
      d.command.action = LoopAction::kFaultReset;
      d.ok = true;
      return d;
    case zenith_acu_kCommandTrackingMode:
      return decode_tracking_mode(s.mode, ctx, d);
    case zenith_acu_kCommandHold:
      law_command = HoldCommand{};
      break;
    case zenith_acu_kCommandPointTo:
      law_command = PointToCommand{site_deg(s.az_deg, s.el_deg)};
      break;
    case zenith_acu_kCommandStow:
      law_command = StowCommand{};
      break;
    case zenith_acu_kCommandMode:
      if (s.mode != zenith_acu_kModeJoint && s.mode != zenith_acu_kModeWorkspace)
        return reject(fmt::format("mode: {} is neither 0 (joint) nor 1 (workspace)", s.mode));
      law_command = ModeCommand{s.mode == zenith_acu_kModeJoint ? ControlMode::kJoint
                                                                : ControlMode::kWorkspace};
      break;
    case zenith_acu_kCommandProgramTrack: {
      ProgramTrackCommand track;
      if (ctx.control && s.points._length > ctx.control->max_track_points) {
        return reject(fmt::format("points: {} points, at most {}", s.points._length,
                                  ctx.control->max_track_points));
      }
      track.points.reserve(s.points._length);
      for (std::uint32_t i = 0; i < s.points._length; ++i) {
        const auto& p = s.points._buffer[i];
        track.points.push_back({p.t_ns, site_deg(p.az_deg, p.el_deg)});
      }
      law_command = std::move(track);
      break;
    }
    default:
      return reject(fmt::format("kind: {} is not a command (0..8)", s.kind));
  }
  if (ctx.control == nullptr) return reject("context: no control configuration");
  d.command.action = LoopAction::kLaw;
  d.command.prepared = ControlLaw::prepare(*ctx.control, law_command, validation_state(ctx.phase),
                                           std::max(ctx.now_ns, s.at_ns), ctx.current_boresight);
  if (!d.command.prepared.result.accepted) {
    // "not accepted in state fault" alone leaves the operator guessing: say which fault.
    if (ctx.phase == AcuPhase::kFault && ctx.faults != 0) {
      char names[160];
      fault_mask_text(ctx.faults, names, sizeof names);
      return reject(fmt::format("{} (latched: {})", d.command.prepared.result.reason, names));
    }
    return reject(d.command.prepared.result.reason);
  }
  d.ok = true;
  return d;
}

}  // namespace zenith::ctl
