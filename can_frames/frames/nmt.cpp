#include "can_frames/frames/nmt.hpp"

#include "can_frames/frames/frame_check.hpp"
#include "can_frames/frames/frame_table.hpp"

namespace zenith::can {
namespace {
constexpr const FrameSpec& kNmt = frame_spec(FrameType::kNmt);
constexpr const SignalSpec& kCommand = signal_of(FrameType::kNmt, "command");
constexpr const SignalSpec& kNode = signal_of(FrameType::kNmt, "node");
constexpr const FrameSpec& kHeartbeat = frame_spec(FrameType::kHeartbeat);
constexpr const SignalSpec& kState = signal_of(FrameType::kHeartbeat, "state");
}  // namespace

CanFrame encode(const NmtFrame& nmt) noexcept {
  CanFrame f = detail::frame_for(kNmt, 0);
  put_raw(f, kCommand, static_cast<std::uint8_t>(nmt.command));
  put_raw(f, kNode, nmt.node);
  return f;
}

DecodeResult decode(const CanFrame& frame, NmtFrame& out) noexcept {
  std::uint8_t node = 0;
  const DecodeResult r = detail::check_frame(frame, kNmt, node);
  if (!r.ok()) return r;
  out.command = static_cast<NmtCommand>(get_raw(frame, kCommand));
  out.node = static_cast<std::uint8_t>(get_raw(frame, kNode));
  return r;
}

CanFrame encode(const Heartbeat& heartbeat) noexcept {
  CanFrame f = detail::frame_for(kHeartbeat, heartbeat.node);
  put_raw(f, kState, static_cast<std::uint8_t>(heartbeat.state));
  return f;
}

DecodeResult decode(const CanFrame& frame, Heartbeat& out) noexcept {
  std::uint8_t node = 0;
  const DecodeResult r = detail::check_frame(frame, kHeartbeat, node);
  if (!r.ok()) return r;
  out.node = node;
  out.state = static_cast<NmtState>(get_raw(frame, kState));
  return r;
}

}  // namespace zenith::can
