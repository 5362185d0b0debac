#include "can_frames/frames/describe.hpp"

#include <fmt/format.h>

#include <numbers>
#include <string_view>
#include <type_traits>

#include "can_frames/frames/decode_any.hpp"
#include "can_frames/frames/frame_table.hpp"
#include "can_frames/frames/scaling.hpp"

namespace zenith::can {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

std::string data_hex(const CanFrame& frame) {
  std::string out;
  const int n = frame.len < 8 ? frame.len : 8;
  for (int i = 0; i < n; ++i) {
    if (i > 0) out += ' ';
    out += fmt::format("{:02X}", frame.data[i]);
  }
  return out;
}

std::string_view value_name(std::span<const ValueName> values, std::uint32_t value) {
  for (const ValueName& v : values) {
    if (v.value == value) return v.name;
  }
  return "?";
}

std::string signal_text(const SignalSpec& s, std::int64_t value) {
  return s.unit.empty() ? fmt::format("{}={}", s.name, value)
                        : fmt::format("{}={} {}", s.name, value, s.unit);
}

std::string sdo_value(std::uint8_t size_bytes, std::uint32_t value) {
  const int digits = 2 * (size_bytes == 0 ? 4 : size_bytes);
  return fmt::format("size={} value=0x{:0{}X} ({})", size_bytes, value, digits, value);
}

std::string sdo_address(std::uint16_t index, std::uint8_t subindex) {
  return fmt::format("index=0x{:04X} subindex=0x{:02X}", index, subindex);
}

struct Describer {
  const CanConfig& config;

  double encoder_deg(std::uint8_t node, std::uint32_t counts) const {
    const int leg = find_node(config.nodes, node).leg;
    const EncoderScaling& s = config.encoders[leg >= 1 ? leg - 1 : 0];
    return encoder_counts_to_rad(s, counts) * kDegPerRad;
  }
  double drive_deg(std::int32_t pu) const { return drive_pu_to_rad(config.drive, pu) * kDegPerRad; }

  std::string operator()(const std::monostate&) const { return {}; }
  std::string operator()(const NmtFrame& v) const {
    const auto command = static_cast<std::uint32_t>(v.command);
    return fmt::format("command={} node={}", value_name(kNmtCommandNames, command),
                       v.node == 0 ? std::string("all") : fmt::format("{}", v.node));
  }
  std::string operator()(const Sync& v) const {
    return v.counter == 0 ? std::string() : fmt::format("counter={}", v.counter);
  }
  std::string operator()(const Emergency& v) const {
    return fmt::format("error_code=0x{:04X} error_register=0x{:02X} manufacturer_data={:02X}",
                       v.error_code, v.error_register, fmt::join(v.manufacturer_data, " "));
  }
  std::string operator()(const Heartbeat& v) const {
    return fmt::format("state={}", value_name(kNmtStateNames, static_cast<std::uint32_t>(v.state)));
  }
  std::string operator()(const SdoDownloadRequest& v) const {
    return fmt::format("download_request {} {}", sdo_address(v.index, v.subindex),
                       sdo_value(v.size_bytes, v.value));
  }
  std::string operator()(const SdoUploadRequest& v) const {
    return fmt::format("upload_request {}", sdo_address(v.index, v.subindex));
  }
  std::string operator()(const SdoUploadResponse& v) const {
    return fmt::format("upload_response {} {}", sdo_address(v.index, v.subindex),
                       sdo_value(v.size_bytes, v.value));
  }
  std::string operator()(const SdoDownloadResponse& v) const {
    return fmt::format("download_response {}", sdo_address(v.index, v.subindex));
  }
  std::string operator()(const SdoAbort& v) const {
    const std::string_view name = sdo_abort_code_name(v.code);
    return fmt::format("abort {} abort_code=0x{:08X} ({})", sdo_address(v.index, v.subindex),
                       v.code, name.empty() ? "unlisted" : name);
  }
  std::string operator()(const EncoderPosition& v) const {
    constexpr const SignalSpec& kPosition = signal_of(FrameType::kEncoderPosition, "position");
    return fmt::format("{} ({:.2f}°)", signal_text(kPosition, v.position_counts),
                       encoder_deg(v.node, v.position_counts));
  }
  std::string operator()(const DriveCommand& v) const {
    constexpr const SignalSpec& kTarget = signal_of(FrameType::kDriveCommand, "target_position");
    return fmt::format("controlword=0x{:04X} {} ({:.2f}°)", v.controlword,
                       signal_text(kTarget, v.target_position_pu), drive_deg(v.target_position_pu));
  }
  std::string operator()(const DriveStatus& v) const {
    constexpr const SignalSpec& kActual = signal_of(FrameType::kDriveStatus, "position_actual");
    return fmt::format("statusword=0x{:04X} {} ({:.2f}°)", v.statusword,
                       signal_text(kActual, v.position_actual_pu), drive_deg(v.position_actual_pu));
  }
  std::string operator()(const DriveVelocity& v) const {
    constexpr const SignalSpec& kVelocity = signal_of(FrameType::kDriveVelocity, "velocity_actual");
    constexpr const SignalSpec& kError = signal_of(FrameType::kDriveVelocity, "following_error");
    return fmt::format("{} ({:.2f}°/s) {} ({:.4f}°)",
                       signal_text(kVelocity, v.velocity_actual_pu_s),
                       drive_deg(v.velocity_actual_pu_s), signal_text(kError, v.following_error_pu),
                       drive_deg(v.following_error_pu));
  }
  std::string operator()(const ReceiverLevel& v) const {
    constexpr const SignalSpec& kLevel = signal_of(FrameType::kReceiverLevel, "level");
    constexpr const SignalSpec& kCn0 = signal_of(FrameType::kReceiverLevel, "cn0");
    return fmt::format(
        "level={:.2f} {} cn0={:.2f} {} locked={} level_valid={} interference={} "
        "counter={}",
        v.level_centi_dbm * kLevel.scale, kLevel.unit, v.cn0_centi_dbhz * kCn0.scale, kCn0.unit,
        int{v.locked}, int{v.level_valid}, int{v.interference}, v.counter);
  }
};

}  // namespace

std::string message_name(FrameType type, std::uint8_t node, const NodeMap& nodes) {
  const FrameSpec& spec = frame_spec(type);
  if (!spec.plus_node) return std::string(spec.message_name);
  return fmt::format("{}_{}", node_name(nodes, node), spec.message_name);
}

std::string describe(const CanFrame& frame, const CanConfig& config) {
  const AnyFrame any = decode_any(frame, config.nodes);
  if (!any.known) {
    const bool error = (frame.flags & kFlagError) != 0;
    std::string text =
        fmt::format("{} id=0x{:X} len={}", error ? "error_frame" : "unknown", frame.id, frame.len);
    if ((frame.flags & kFlagExtended) != 0) text += " extended";
    if ((frame.flags & kFlagRtr) != 0) text += " rtr";
    if (frame.len > 0 && (frame.flags & kFlagRtr) == 0) text += " data=" + data_hex(frame);
    return text;
  }
  std::string text = message_name(any.type, any.node, config.nodes);
  if (!any.result.ok()) {
    text += fmt::format(" {}", to_string(any.result.status));
    if (any.result.byte >= 0) text += fmt::format(" at byte {}", any.result.byte);
    if ((frame.flags & kFlagRtr) != 0) return text + ": remote request";
    text += fmt::format(": {} bytes", frame.len);
    if (frame.len > 0) {
      text += ' ';  // (not " " + data_hex(): GCC 12 at -O3 takes that for an overlapping memcpy)
      text += data_hex(frame);
    }
    return text;
  }
  const std::string signals = std::visit(Describer{config}, any.value);
  if (!signals.empty()) text += " " + signals;
  return text;
}

std::string describe(const CanFrame& frame, const NodeMap& nodes) {
  CanConfig config;
  config.nodes = nodes;
  return describe(frame, config);
}

}  // namespace zenith::can
