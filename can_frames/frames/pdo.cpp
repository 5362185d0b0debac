#include "can_frames/frames/pdo.hpp"

#include "can_frames/frames/frame_check.hpp"
#include "can_frames/frames/frame_table.hpp"

namespace zenith::can {
namespace {
constexpr const FrameSpec& kEncoder = frame_spec(FrameType::kEncoderPosition);
constexpr const SignalSpec& kPosition = signal_of(FrameType::kEncoderPosition, "position");

constexpr const FrameSpec& kCommand = frame_spec(FrameType::kDriveCommand);
constexpr const SignalSpec& kControlword = signal_of(FrameType::kDriveCommand, "controlword");
constexpr const SignalSpec& kTarget = signal_of(FrameType::kDriveCommand, "target_position");

constexpr const FrameSpec& kStatus = frame_spec(FrameType::kDriveStatus);
constexpr const SignalSpec& kStatusword = signal_of(FrameType::kDriveStatus, "statusword");
constexpr const SignalSpec& kActual = signal_of(FrameType::kDriveStatus, "position_actual");

constexpr const FrameSpec& kVelocity = frame_spec(FrameType::kDriveVelocity);
constexpr const SignalSpec& kVelocityActual =
    signal_of(FrameType::kDriveVelocity, "velocity_actual");
constexpr const SignalSpec& kFollowingError =
    signal_of(FrameType::kDriveVelocity, "following_error");

constexpr const FrameSpec& kReceiver = frame_spec(FrameType::kReceiverLevel);
constexpr const SignalSpec& kLevel = signal_of(FrameType::kReceiverLevel, "level");
constexpr const SignalSpec& kCn0 = signal_of(FrameType::kReceiverLevel, "cn0");
constexpr const SignalSpec& kLocked = signal_of(FrameType::kReceiverLevel, "locked");
constexpr const SignalSpec& kLevelValid = signal_of(FrameType::kReceiverLevel, "level_valid");
constexpr const SignalSpec& kInterference = signal_of(FrameType::kReceiverLevel, "interference");
constexpr const SignalSpec& kCounter = signal_of(FrameType::kReceiverLevel, "counter");
}  // namespace

CanFrame encode(const EncoderPosition& position) noexcept {
  CanFrame f = detail::frame_for(kEncoder, position.node);
  put_raw(f, kPosition, position.position_counts);
  return f;
}

DecodeResult decode(const CanFrame& frame, EncoderPosition& out) noexcept {
  std::uint8_t node = 0;
  const DecodeResult r = detail::check_frame(frame, kEncoder, node);
  if (!r.ok()) return r;
  out.node = node;
  out.position_counts = static_cast<std::uint32_t>(get_raw(frame, kPosition));
  return r;
}

CanFrame encode(const DriveCommand& command) noexcept {
  CanFrame f = detail::frame_for(kCommand, command.node);
  put_raw(f, kControlword, command.controlword);
  put_value(f, kTarget, command.target_position_pu);
  return f;
}

DecodeResult decode(const CanFrame& frame, DriveCommand& out) noexcept {
  std::uint8_t node = 0;
  const DecodeResult r = detail::check_frame(frame, kCommand, node);
  if (!r.ok()) return r;
  out.node = node;
  out.controlword = static_cast<std::uint16_t>(get_raw(frame, kControlword));
  out.target_position_pu = static_cast<std::int32_t>(get_value(frame, kTarget));
  return r;
}

CanFrame encode(const DriveStatus& status) noexcept {
  CanFrame f = detail::frame_for(kStatus, status.node);
  put_raw(f, kStatusword, status.statusword);
  put_value(f, kActual, status.position_actual_pu);
  return f;
}

DecodeResult decode(const CanFrame& frame, DriveStatus& out) noexcept {
  std::uint8_t node = 0;
  const DecodeResult r = detail::check_frame(frame, kStatus, node);
  if (!r.ok()) return r;
  out.node = node;
  out.statusword = static_cast<std::uint16_t>(get_raw(frame, kStatusword));
  out.position_actual_pu = static_cast<std::int32_t>(get_value(frame, kActual));
  return r;
}

CanFrame encode(const DriveVelocity& velocity) noexcept {
  CanFrame f = detail::frame_for(kVelocity, velocity.node);
  put_value(f, kVelocityActual, velocity.velocity_actual_pu_s);
  put_value(f, kFollowingError, velocity.following_error_pu);
  return f;
}

DecodeResult decode(const CanFrame& frame, DriveVelocity& out) noexcept {
  std::uint8_t node = 0;
  const DecodeResult r = detail::check_frame(frame, kVelocity, node);
  if (!r.ok()) return r;
  out.node = node;
  out.velocity_actual_pu_s = static_cast<std::int32_t>(get_value(frame, kVelocityActual));
  out.following_error_pu = static_cast<std::int32_t>(get_value(frame, kFollowingError));
  return r;
}

CanFrame encode(const ReceiverLevel& level) noexcept {
  CanFrame f = detail::frame_for(kReceiver, level.node);
  put_value(f, kLevel, level.level_centi_dbm);
  put_raw(f, kCn0, level.cn0_centi_dbhz);
  put_raw(f, kLocked, level.locked ? 1 : 0);
  put_raw(f, kLevelValid, level.level_valid ? 1 : 0);
  put_raw(f, kInterference, level.interference ? 1 : 0);
  put_raw(f, kCounter, level.counter);
  return f;
}

DecodeResult decode(const CanFrame& frame, ReceiverLevel& out) noexcept {
  std::uint8_t node = 0;
  const DecodeResult r = detail::check_frame(frame, kReceiver, node);
  if (!r.ok()) return r;
  out.node = node;
  out.level_centi_dbm = static_cast<std::int16_t>(get_value(frame, kLevel));
  out.cn0_centi_dbhz = static_cast<std::uint16_t>(get_raw(frame, kCn0));
  out.locked = get_raw(frame, kLocked) != 0;
  out.level_valid = get_raw(frame, kLevelValid) != 0;
  out.interference = get_raw(frame, kInterference) != 0;
  out.counter = static_cast<std::uint8_t>(get_raw(frame, kCounter));
  return r;
}

}  // namespace zenith::can
