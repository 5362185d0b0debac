#include "can_frames/frames/decode_any.hpp"

#include <type_traits>

#include "can_frames/frames/frame_check.hpp"
#include "can_frames/frames/frame_table.hpp"

namespace zenith::can {
namespace {

bool sdo_specifier_unsupported(bool client, std::uint8_t cs) noexcept {
  if (client) {
    return cs == kCcsDownloadSegment || cs == kCcsUploadSegment || cs == kCcsBlockUpload ||
           cs == kCcsBlockDownload;
  }
  return cs == kScsUploadSegment || cs == kScsDownloadSegment || cs == kScsBlockDownload ||
         cs == kScsBlockUpload;
}

std::optional<FrameType> classify_sdo(const CanFrame& frame, bool client) noexcept {
  const FrameType fallback =
      client ? FrameType::kSdoDownloadRequest : FrameType::kSdoUploadResponse;
  if (frame.len == 0 || (frame.flags & kFlagRtr) != 0) return fallback;
  const auto cs = static_cast<std::uint8_t>(frame.data[0] >> 5);
  for (const FrameSpec& spec : kFrameTable) {
    if (spec.id_base == function_code_of(frame.id) && spec.mux_value == cs) return spec.type;
  }
  return fallback;
}

template <typename T>
void decode_into(const CanFrame& frame, AnyFrame& any) noexcept {
  T value;
  any.result = decode(frame, value);
  if (any.result.ok()) any.value = value;
}

}  // namespace

std::optional<FrameType> classify(const CanFrame& frame, const NodeMap& nodes) noexcept {
  if ((frame.flags & (kFlagExtended | kFlagError)) != 0 || frame.id > kStandardIdMask) {
    return std::nullopt;
  }
  const std::uint16_t function = function_code_of(frame.id);
  const std::uint8_t node = node_of(frame.id);
  const NodeRole role = find_node(nodes, node).role;
  switch (function) {
    case kIdNmt:
      if (node == 0) return FrameType::kNmt;
      break;
    case kIdSync:  // == kIdEmcyBase
      return node == 0 ? FrameType::kSync : FrameType::kEmergency;
    case kIdTpdo1Base:
      if (role == NodeRole::kEncoder) return FrameType::kEncoderPosition;
      if (role == NodeRole::kDrive) return FrameType::kDriveStatus;
      if (role == NodeRole::kReceiver) return FrameType::kReceiverLevel;
      break;
    case kIdRpdo1Base:
      if (role == NodeRole::kDrive) return FrameType::kDriveCommand;
      break;
    case kIdTpdo2Base:
      if (role == NodeRole::kDrive) return FrameType::kDriveVelocity;
      break;
    case kIdSdoServerToClientBase:
      if (node != 0) return classify_sdo(frame, false);
      break;
    case kIdSdoClientToServerBase:
      if (node != 0) return classify_sdo(frame, true);
      break;
    case kIdHeartbeatBase:
      if (node != 0) return FrameType::kHeartbeat;
      break;
    default:
      break;
  }
  return std::nullopt;
}

AnyFrame decode_any(const CanFrame& frame, const NodeMap& nodes) noexcept {
  AnyFrame any;
  const std::optional<FrameType> type = classify(frame, nodes);
  if (!type) return any;
  any.known = true;
  any.type = *type;
  any.node = frame_spec(*type).plus_node ? node_of(frame.id) : 0;

  const FrameSpec& spec = frame_spec(*type);
  if (spec.mux_value >= 0) {
    // The specifier is only meaningful once flags and length are right.
    std::uint8_t node = 0;
    const DecodeResult envelope = detail::check_envelope(frame, spec, node);
    const bool client = spec.id_base == kIdSdoClientToServerBase;
    if (envelope.ok() &&
        sdo_specifier_unsupported(client, static_cast<std::uint8_t>(frame.data[0] >> 5))) {
      any.result = {DecodeStatus::kUnsupported};
      return any;
    }
  }

  switch (*type) {
    case FrameType::kNmt:
      decode_into<NmtFrame>(frame, any);
      break;
    case FrameType::kSync:
      decode_into<Sync>(frame, any);
      break;
    case FrameType::kEmergency:
      decode_into<Emergency>(frame, any);
      break;
    case FrameType::kHeartbeat:
      decode_into<Heartbeat>(frame, any);
      break;
    case FrameType::kSdoDownloadRequest:
      decode_into<SdoDownloadRequest>(frame, any);
      break;
    case FrameType::kSdoUploadRequest:
      decode_into<SdoUploadRequest>(frame, any);
      break;
    case FrameType::kSdoUploadResponse:
      decode_into<SdoUploadResponse>(frame, any);
      break;
    case FrameType::kSdoDownloadResponse:
      decode_into<SdoDownloadResponse>(frame, any);
      break;
    case FrameType::kSdoClientAbort:
    case FrameType::kSdoServerAbort:
      decode_into<SdoAbort>(frame, any);
      break;
    case FrameType::kEncoderPosition:
      decode_into<EncoderPosition>(frame, any);
      break;
    case FrameType::kDriveCommand:
      decode_into<DriveCommand>(frame, any);
      break;
    case FrameType::kDriveStatus:
      decode_into<DriveStatus>(frame, any);
      break;
    case FrameType::kDriveVelocity:
      decode_into<DriveVelocity>(frame, any);
      break;
    case FrameType::kReceiverLevel:
      decode_into<ReceiverLevel>(frame, any);
      break;
  }
  return any;
}

CanFrame encode_any(const FrameValue& value) noexcept {
  return std::visit(
      [](const auto& v) -> CanFrame {
        if constexpr (std::is_same_v<std::decay_t<decltype(v)>, std::monostate>) {
          return CanFrame{};
        } else {
          return encode(v);
        }
      },
      value);
}

}  // namespace zenith::can
