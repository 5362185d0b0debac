// The shape of the frame table (frame_table.hpp): what Zenith knows about each frame type and
// each of its signals. The codecs, the DBC file, the frame reference and describe() all read it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace zenith::can {

/// Every frame type Zenith encodes and decodes. The frame table holds them in this order.
enum class FrameType : std::uint8_t {
  kNmt,
  kSync,
  kEmergency,
  kHeartbeat,  ///< also the boot-up message (state 0)
  kSdoDownloadRequest,
  kSdoUploadRequest,
  kSdoClientAbort,
  kSdoUploadResponse,
  kSdoDownloadResponse,
  kSdoServerAbort,
  kEncoderPosition,  ///< encoder TPDO1
  kDriveCommand,     ///< drive RPDO1
  kDriveStatus,      ///< drive TPDO1
  kDriveVelocity,    ///< drive TPDO2
  kReceiverLevel,    ///< tracking receiver TPDO1
};
inline constexpr std::size_t kFrameTypeCount = 15;

/// A named value of an enumerated signal (NMT command, NMT state, SDO specifier, abort code).
struct ValueName {
  std::uint32_t value = 0;
  std::string_view name = {};         ///< snake_case; DBC VAL_ text and describe() output
  std::string_view description = {};  ///< for the frame reference; may be empty
};

struct SignalSpec {
  std::string_view name = {};
  std::uint8_t start_bit = 0;  ///< little-endian (DBC @1): bit 0 is the LSB of data[0]
  std::uint8_t length_bits = 0;
  bool is_signed = false;
  double scale = 1.0;  ///< physical = raw * scale + offset
  double offset = 0.0;
  std::string_view unit = {};
  double min = 0.0;  ///< physical; decoders reject raw values outside [min, max]
  double max = 0.0;
  std::uint16_t object_index = 0;  ///< CANopen object the signal carries; 0: none
  std::uint8_t object_subindex = 0;
  std::string_view description = {};
  std::span<const ValueName> values = {};
  bool values_exhaustive = false;  ///< decoders reject values missing from `values`
};

/// Who sends a frame. The ACU is the controller: NMT master, SYNC producer, SDO client.
enum class Direction : std::uint8_t {
  kAcuBroadcast,  ///< fixed id, from the ACU to all nodes of `roles`
  kAcuToNode,     ///< id base + node, from the ACU to that node
  kNodeToAcu,     ///< id base + node, from that node to the ACU
};

/// Node roles (bit mask) a frame type applies to.
inline constexpr std::uint8_t kRoleDrives = 0x1;
inline constexpr std::uint8_t kRoleEncoders = 0x2;
inline constexpr std::uint8_t kRoleReceiver = 0x4;
inline constexpr std::uint8_t kRoleAllNodes = kRoleDrives | kRoleEncoders | kRoleReceiver;

struct FrameSpec {
  FrameType type{};
  std::string_view name = {};  ///< frame type, e.g. "SDO_UPLOAD_REQUEST"
  /// Message name on the bus (DBC BO_, describe()); node-addressed frames are prefixed with the
  /// node's name, e.g. "ENC1_POSITION", "RCV_LEVEL". Frame types sharing an identifier share this
  /// name.
  std::string_view message_name = {};
  std::uint16_t id_base = 0;
  bool plus_node = false;  ///< id = id_base + node (1..127); otherwise id = id_base
  std::uint8_t min_len = 0;
  std::uint8_t max_len = 0;
  Direction direction{};
  std::uint8_t roles = 0;
  /// For frame types that share an identifier (SDO): the value of signals[0], the command
  /// specifier, that selects this type (DBC multiplexing). -1: the identifier is this type's own.
  std::int16_t mux_value = -1;
  std::uint16_t cycle_ms = 0;       ///< transmission period on Zenith's bus; 0: event-driven
  std::string_view reference = {};  ///< the CiA document that defines the frame
  std::string_view description = {};
  std::span<const SignalSpec> signals = {};
};

}  // namespace zenith::can
