// Test helpers: frames written out by hand, one valid frame per frame type, and a decoder
// dispatch by frame type (each type's own decoder, not decode_any).
#pragma once

#include <cstdint>
#include <initializer_list>

#include "can_frames/bus/can_frame.hpp"
#include "can_frames/frames/decode_any.hpp"
#include "can_frames/frames/frame_table.hpp"

namespace zenith::can::testing {

inline CanFrame make_frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes,
                           std::uint8_t flags = 0) {
  CanFrame f;
  f.id = id;
  f.flags = flags;
  for (std::uint8_t b : bytes) f.data[f.len++] = b;
  return f;
}

/// A valid frame of each type, all values zero where zero is allowed; PDOs use the default
/// node map's nodes (leg 1, the receiver), the others node 1.
inline FrameValue base_value(FrameType type) {
  switch (type) {
    case FrameType::kNmt:
      return NmtFrame{NmtCommand::kStart, 0};
    case FrameType::kSync:
      return Sync{1};
    case FrameType::kEmergency:
      return Emergency{1, 0, 0, {}};
    case FrameType::kHeartbeat:
      return Heartbeat{1, NmtState::kBootUp};
    case FrameType::kSdoDownloadRequest:
      return SdoDownloadRequest{1, 0, 0, 4, 0};
    case FrameType::kSdoUploadRequest:
      return SdoUploadRequest{1, 0, 0};
    case FrameType::kSdoClientAbort:
      return SdoAbort{1, SdoChannel::kClientToServer, 0, 0, 0};
    case FrameType::kSdoUploadResponse:
      return SdoUploadResponse{1, 0, 0, 4, 0};
    case FrameType::kSdoDownloadResponse:
      return SdoDownloadResponse{1, 0, 0};
    case FrameType::kSdoServerAbort:
      return SdoAbort{1, SdoChannel::kServerToClient, 0, 0, 0};
    case FrameType::kEncoderPosition:
      return EncoderPosition{kDefaultNodeMap.encoder_nodes[0], 0};
    case FrameType::kDriveCommand:
      return DriveCommand{kDefaultNodeMap.drive_nodes[0], 0, 0};
    case FrameType::kDriveStatus:
      return DriveStatus{kDefaultNodeMap.drive_nodes[0], 0, 0};
    case FrameType::kDriveVelocity:
      return DriveVelocity{kDefaultNodeMap.drive_nodes[0], 0, 0};
    case FrameType::kReceiverLevel:
      return ReceiverLevel{.node = kDefaultNodeMap.receiver_node};
  }
  return {};
}

inline CanFrame base_frame(FrameType type) { return encode_any(base_value(type)); }

template <typename T>
DecodeResult decode_with(const CanFrame& frame) {
  T out;
  return decode(frame, out);
}

/// The frame type's own decoder.
inline DecodeResult decode_as(FrameType type, const CanFrame& frame) {
  switch (type) {
    case FrameType::kNmt:
      return decode_with<NmtFrame>(frame);
    case FrameType::kSync:
      return decode_with<Sync>(frame);
    case FrameType::kEmergency:
      return decode_with<Emergency>(frame);
    case FrameType::kHeartbeat:
      return decode_with<Heartbeat>(frame);
    case FrameType::kSdoDownloadRequest:
      return decode_with<SdoDownloadRequest>(frame);
    case FrameType::kSdoUploadRequest:
      return decode_with<SdoUploadRequest>(frame);
    case FrameType::kSdoClientAbort:
    case FrameType::kSdoServerAbort:
      return decode_with<SdoAbort>(frame);
    case FrameType::kSdoUploadResponse:
      return decode_with<SdoUploadResponse>(frame);
    case FrameType::kSdoDownloadResponse:
      return decode_with<SdoDownloadResponse>(frame);
    case FrameType::kEncoderPosition:
      return decode_with<EncoderPosition>(frame);
    case FrameType::kDriveCommand:
      return decode_with<DriveCommand>(frame);
    case FrameType::kDriveStatus:
      return decode_with<DriveStatus>(frame);
    case FrameType::kDriveVelocity:
      return decode_with<DriveVelocity>(frame);
    case FrameType::kReceiverLevel:
      return decode_with<ReceiverLevel>(frame);
  }
  return {DecodeStatus::kUnsupported};
}

inline constexpr FrameType kAllFrameTypes[] = {
    FrameType::kNmt,
    FrameType::kSync,
    FrameType::kEmergency,
    FrameType::kHeartbeat,
    FrameType::kSdoDownloadRequest,
    FrameType::kSdoUploadRequest,
    FrameType::kSdoClientAbort,
    FrameType::kSdoUploadResponse,
    FrameType::kSdoDownloadResponse,
    FrameType::kSdoServerAbort,
    FrameType::kEncoderPosition,
    FrameType::kDriveCommand,
    FrameType::kDriveStatus,
    FrameType::kDriveVelocity,
    FrameType::kReceiverLevel,
};
static_assert(std::size(kAllFrameTypes) == kFrameTypeCount);

}  // namespace zenith::can::testing
