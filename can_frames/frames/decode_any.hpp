// Classify any frame on Zenith's bus (which frame type, which node) and decode it. This powers
// `zenith-candump --decode` and the bench's bus checks. Frames that are none of the frame types
// (other identifiers, extended ids, error frames, PDOs of nodes not in the node map) come back
// with known = false: unknown, not an error.
#pragma once

#include <cstdint>
#include <optional>
#include <variant>

#include "can_frames/bus/can_frame.hpp"
#include "can_frames/frames/decode_status.hpp"
#include "can_frames/frames/emcy.hpp"
#include "can_frames/frames/frame_spec.hpp"
#include "can_frames/frames/nmt.hpp"
#include "can_frames/frames/node_map.hpp"
#include "can_frames/frames/pdo.hpp"
#include "can_frames/frames/sdo.hpp"
#include "can_frames/frames/sync.hpp"

namespace zenith::can {

/// The decoded frame; std::monostate when the frame is unknown or did not decode. SdoAbort
/// serves both kSdoClientAbort and kSdoServerAbort.
using FrameValue =
    std::variant<std::monostate, NmtFrame, Sync, Emergency, Heartbeat, SdoDownloadRequest,
                 SdoUploadRequest, SdoUploadResponse, SdoDownloadResponse, SdoAbort,
                 EncoderPosition, DriveCommand, DriveStatus, DriveVelocity, ReceiverLevel>;

struct AnyFrame {
  bool known = false;     ///< the identifier is one of the frame types'
  FrameType type{};       ///< valid when known
  std::uint8_t node = 0;  ///< from the identifier; 0 for NMT, SYNC and unknown frames
  DecodeResult result;    ///< when known: kOk and `value` holds the frame, or what was wrong
  FrameValue value;
};

/// The frame type an identifier stands for, by function code and node role. On the SDO
/// identifiers the command specifier (byte 0) picks the type; when it cannot (remote request,
/// empty frame, segmented or block specifier) the channel's first type is returned
/// (kSdoDownloadRequest or kSdoUploadResponse): they share the message name.
std::optional<FrameType> classify(const CanFrame& frame, const NodeMap& nodes) noexcept;

/// classify() then the type's decoder. Segmented and block SDO specifiers give kUnsupported.
/// No allocation.
AnyFrame decode_any(const CanFrame& frame, const NodeMap& nodes) noexcept;

/// The matching encode(); an empty frame (id 0, len 0) for std::monostate.
CanFrame encode_any(const FrameValue& value) noexcept;

}  // namespace zenith::can
