// The frame table: the single source of truth for every CANopen frame Zenith puts on the bus
// (DESIGN.md §5). The codecs read their layouts and value ranges from it, zenith-canframes
// writes can_frames/zenith.dbc and docs/can-frames.md from it, describe() names signals from it.
// Change a frame here, then regenerate both files (the regeneration test says how).
#pragma once

#include <array>
#include <cstddef>
#include <string_view>

#include "can_frames/frames/canopen_ids.hpp"
#include "can_frames/frames/canopen_values.hpp"
#include "can_frames/frames/frame_spec.hpp"
#include "can_frames/frames/sdo_abort_codes.hpp"

namespace zenith::can {

inline constexpr double kU8Max = 255.0;
inline constexpr double kU16Max = 65535.0;
inline constexpr double kU32Max = 4294967295.0;
inline constexpr double kI32Min = -2147483648.0;
inline constexpr double kI32Max = 2147483647.0;

// ---- NMT, SYNC, EMCY, heartbeat (CiA 301) ----

inline constexpr std::array<SignalSpec, 2> kNmtSignals{{
    {.name = "command",
     .start_bit = 0,
     .length_bits = 8,
     .min = 1,
     .max = 130,
     .description = "NMT command specifier",
     .values = kNmtCommandNames,
     .values_exhaustive = true},
    {.name = "node",
     .start_bit = 8,
     .length_bits = 8,
     .max = 127,
     .description = "addressed node id; 0 addresses all nodes"},
}};

inline constexpr std::array<SignalSpec, 1> kSyncSignals{{
    {.name = "counter",
     .start_bit = 0,
     .length_bits = 8,
     .min = 1,
     .max = 240,
     .description = "optional SYNC counter, 1 up to the producer's overflow value 0x1019 (at most "
                    "240), then 1 again; absent (no data) when 0x1019 is 0"},
}};

inline constexpr std::array<SignalSpec, 3> kEmergencySignals{{
    {.name = "error_code",
     .start_bit = 0,
     .length_bits = 16,
     .max = kU16Max,
     .description = "emergency error code (CiA 301, CiA 402 for drives); 0x0000 is error reset"},
    {.name = "error_register",
     .start_bit = 16,
     .length_bits = 8,
     .max = kU8Max,
     .object_index = 0x1001,
     .description = "error register: bit 0 generic, 1 current, 2 voltage, 3 temperature, "
                    "4 communication, 5 device profile, 7 manufacturer"},
    {.name = "manufacturer_data",
     .start_bit = 24,
     .length_bits = 40,
     .max = 1099511627775.0,
     .description = "manufacturer-specific error field, bytes 3..7"},
}};

inline constexpr std::array<SignalSpec, 1> kHeartbeatSignals{{
    {.name = "state",
     .start_bit = 0,
     .length_bits = 8,
     .max = 127,
     .description = "NMT state of the producer; 0 is the boot-up message",
     .values = kNmtStateNames,
     .values_exhaustive = true},
}};

// ---- SDO expedited transfer (CiA 301). Byte 0 is the command byte: specifier in bits 7..5,
// then n (bits 3..2), e (bit 1), s (bit 0); bit 4 is reserved. The specifier multiplexes the
// frame types that share an identifier. ----

inline constexpr SignalSpec kSdoCcs{.name = "ccs",
                                    .start_bit = 5,
                                    .length_bits = 3,
                                    .max = 7,
                                    .description = "client command specifier",
                                    .values = kSdoClientCommandNames};
inline constexpr SignalSpec kSdoScs{.name = "scs",
                                    .start_bit = 5,
                                    .length_bits = 3,
                                    .max = 7,
                                    .description = "server command specifier",
                                    .values = kSdoServerCommandNames};
inline constexpr SignalSpec kSdoN{.name = "n",
                                  .start_bit = 2,
                                  .length_bits = 2,
                                  .max = 3,
                                  .description =
                                      "bytes of data that hold no data, valid with e = 1 "
                                      "and s = 1: the size is 4 - n bytes"};
inline constexpr SignalSpec kSdoE{
    .name = "e",
    .start_bit = 1,
    .length_bits = 1,
    .max = 1,
    .description = "expedited transfer: 1 (0 starts a segmented transfer, unsupported)"};
inline constexpr SignalSpec kSdoS{.name = "s",
                                  .start_bit = 0,
                                  .length_bits = 1,
                                  .max = 1,
                                  .description = "size indicated: 1 when n gives the data size"};
inline constexpr SignalSpec kSdoIndex{.name = "index",
                                      .start_bit = 8,
                                      .length_bits = 16,
                                      .max = kU16Max,
                                      .description = "object dictionary index"};
inline constexpr SignalSpec kSdoSubindex{.name = "subindex",
                                         .start_bit = 24,
                                         .length_bits = 8,
                                         .max = kU8Max,
                                         .description = "object dictionary sub-index"};
inline constexpr SignalSpec kSdoData{
    .name = "data",
    .start_bit = 32,
    .length_bits = 32,
    .max = kU32Max,
    .description = "expedited data, little-endian; bytes past the indicated size are undefined"};
inline constexpr SignalSpec kSdoAbortCode{.name = "abort_code",
                                          .start_bit = 32,
                                          .length_bits = 32,
                                          .max = kU32Max,
                                          .description = "SDO abort code",
                                          .values = kSdoAbortCodeNames};

inline constexpr std::array<SignalSpec, 7> kSdoDownloadRequestSignals{
    {kSdoCcs, kSdoN, kSdoE, kSdoS, kSdoIndex, kSdoSubindex, kSdoData}};
inline constexpr std::array<SignalSpec, 3> kSdoUploadRequestSignals{
    {kSdoCcs, kSdoIndex, kSdoSubindex}};
inline constexpr std::array<SignalSpec, 4> kSdoClientAbortSignals{
    {kSdoCcs, kSdoIndex, kSdoSubindex, kSdoAbortCode}};
inline constexpr std::array<SignalSpec, 7> kSdoUploadResponseSignals{
    {kSdoScs, kSdoN, kSdoE, kSdoS, kSdoIndex, kSdoSubindex, kSdoData}};
inline constexpr std::array<SignalSpec, 3> kSdoDownloadResponseSignals{
    {kSdoScs, kSdoIndex, kSdoSubindex}};
inline constexpr std::array<SignalSpec, 4> kSdoServerAbortSignals{
    {kSdoScs, kSdoIndex, kSdoSubindex, kSdoAbortCode}};

// ---- PDOs: encoder CiA 406, drives CiA 402 (cyclic synchronous position, 0x6060 = 8) ----

inline constexpr std::array<SignalSpec, 1> kEncoderPositionSignals{{
    {.name = "position",
     .start_bit = 0,
     .length_bits = 32,
     .unit = "counts",
     .max = kU32Max,
     .object_index = 0x6004,
     .description = "position value; single-turn counts 0 .. resolution - 1 (0x6001, default "
                    "65536 per revolution)"},
}};

inline constexpr std::array<SignalSpec, 2> kDriveCommandSignals{{
    {.name = "controlword",
     .start_bit = 0,
     .length_bits = 16,
     .max = kU16Max,
     .object_index = 0x6040,
     .description = "CiA 402 controlword: 0x000F enables operation, bit 2 clear is quick stop, "
                    "bit 7 resets a fault"},
    {.name = "target_position",
     .start_bit = 16,
     .length_bits = 32,
     .is_signed = true,
     .unit = "pu",
     .min = kI32Min,
     .max = kI32Max,
     .object_index = 0x607A,
     .description = "target position in drive position units (pu, default 2^20 per joint "
                    "revolution), applied at the next SYNC"},
}};

inline constexpr std::array<SignalSpec, 2> kDriveStatusSignals{{
    {.name = "statusword",
     .start_bit = 0,
     .length_bits = 16,
     .max = kU16Max,
     .object_index = 0x6041,
     .description = "CiA 402 statusword: device state in bits 0..3, 5, 6 (operation enabled is "
                    "xx1x0111 in those bits); bit 13 following error in CSP"},
    {.name = "position_actual",
     .start_bit = 16,
     .length_bits = 32,
     .is_signed = true,
     .unit = "pu",
     .min = kI32Min,
     .max = kI32Max,
     .object_index = 0x6064,
     .description = "position actual value in drive position units"},
}};

inline constexpr std::array<SignalSpec, 2> kDriveVelocitySignals{{
    {.name = "velocity_actual",
     .start_bit = 0,
     .length_bits = 32,
     .is_signed = true,
     .unit = "pu/s",
     .min = kI32Min,
     .max = kI32Max,
     .object_index = 0x606C,
     .description = "velocity actual value in drive position units per second"},
    {.name = "following_error",
     .start_bit = 32,
     .length_bits = 32,
     .is_signed = true,
     .unit = "pu",
     .min = kI32Min,
     .max = kI32Max,
     .object_index = 0x60F4,
     .description = "following error actual value: demand minus actual position"},
}};

// ---- Tracking receiver TPDO1: manufacturer-specific objects 0x2100..0x2103 (no CiA profile
// covers beacon receivers). Level and C/N0 in 0.01 dB steps, little-endian. ----

inline constexpr std::array<SignalSpec, 7> kReceiverLevelSignals{{
    {.name = "level",
     .start_bit = 0,
     .length_bits = 16,
     .is_signed = true,
     .scale = 0.01,
     .unit = "dBm",
     .min = -327.68,
     .max = 327.67,
     .object_index = 0x2100,
     .description = "beacon level at the receiver's input, averaged over the averaging time "
                    "0x2110; saturates at the ends of its range, never wraps"},
    {.name = "cn0",
     .start_bit = 16,
     .length_bits = 16,
     .scale = 0.01,
     .unit = "dB-Hz",
     .max = 655.35,
     .object_index = 0x2101,
     .description = "estimated carrier to noise density ratio C/N0; saturates at 0 and 655.35"},
    {.name = "locked",
     .start_bit = 32,
     .length_bits = 1,
     .max = 1,
     .object_index = 0x2102,
     .description = "status bit 0: carrier lock, the level is the beacon's"},
    {.name = "level_valid",
     .start_bit = 33,
     .length_bits = 1,
     .max = 1,
     .object_index = 0x2102,
     .description = "status bit 1: locked for at least one whole averaging window"},
    {.name = "interference",
     .start_bit = 34,
     .length_bits = 1,
     .max = 1,
     .object_index = 0x2102,
     .description = "status bit 2: a second carrier detected in the receiver's band"},
    {.name = "status_reserved",
     .start_bit = 35,
     .length_bits = 5,
     .max = 0,
     .object_index = 0x2102,
     .description = "status bits 3..7: zero"},
    {.name = "counter",
     .start_bit = 40,
     .length_bits = 8,
     .max = kU8Max,
     .object_index = 0x2103,
     .description = "measurement counter: 1 more with each measurement sent, 255 then 0"},
}};

// ---- The table, in FrameType order ----

inline constexpr std::array<FrameSpec, kFrameTypeCount> kFrameTable{{
    {.type = FrameType::kNmt,
     .name = "NMT",
     .message_name = "NMT",
     .id_base = kIdNmt,
     .min_len = 2,
     .max_len = 2,
     .direction = Direction::kAcuBroadcast,
     .roles = kRoleAllNodes,
     .reference = "CiA 301, NMT node control",
     .description = "NMT command from the master: moves one node, or all (node 0), to another "
                    "NMT state",
     .signals = kNmtSignals},
    {.type = FrameType::kSync,
     .name = "SYNC",
     .message_name = "SYNC",
     .id_base = kIdSync,
     .min_len = 0,
     .max_len = 1,
     .direction = Direction::kAcuBroadcast,
     .roles = kRoleDrives | kRoleReceiver,
     .cycle_ms = 10,
     .reference = "CiA 301, SYNC",
     .description = "SYNC from the ACU every 10 ms (from the plant in lockstep); the drives "
                    "apply RPDO1 and send their TPDOs on it, the receiver its TPDO. No data, or "
                    "the 1-byte counter",
     .signals = kSyncSignals},
    {.type = FrameType::kEmergency,
     .name = "EMCY",
     .message_name = "EMCY",
     .id_base = kIdEmcyBase,
     .plus_node = true,
     .min_len = 8,
     .max_len = 8,
     .direction = Direction::kNodeToAcu,
     .roles = kRoleAllNodes,
     .reference = "CiA 301, EMCY",
     .description = "emergency message, sent once when an error occurs or is cleared",
     .signals = kEmergencySignals},
    {.type = FrameType::kHeartbeat,
     .name = "HEARTBEAT",
     .message_name = "HEARTBEAT",
     .id_base = kIdHeartbeatBase,
     .plus_node = true,
     .min_len = 1,
     .max_len = 1,
     .direction = Direction::kNodeToAcu,
     .roles = kRoleAllNodes,
     .reference = "CiA 301, heartbeat and boot-up",
     .description = "heartbeat, every producer heartbeat time 0x1017; the boot-up message is "
                    "the same frame with state 0",
     .signals = kHeartbeatSignals},
    {.type = FrameType::kSdoDownloadRequest,
     .name = "SDO_DOWNLOAD_REQUEST",
     .message_name = "SDO_CLIENT",
     .id_base = kIdSdoClientToServerBase,
     .plus_node = true,
     .min_len = 8,
     .max_len = 8,
     .direction = Direction::kAcuToNode,
     .roles = kRoleAllNodes,
     .mux_value = kCcsInitiateDownload,
     .reference = "CiA 301, SDO expedited download",
     .description = "expedited download (write) of 1..4 bytes to an object",
     .signals = kSdoDownloadRequestSignals},
    {.type = FrameType::kSdoUploadRequest,
     .name = "SDO_UPLOAD_REQUEST",
     .message_name = "SDO_CLIENT",
     .id_base = kIdSdoClientToServerBase,
     .plus_node = true,
     .min_len = 8,
     .max_len = 8,
     .direction = Direction::kAcuToNode,
     .roles = kRoleAllNodes,
     .mux_value = kCcsInitiateUpload,
     .reference = "CiA 301, SDO upload",
     .description = "upload (read) request for an object; bytes 4..7 reserved",
     .signals = kSdoUploadRequestSignals},
    {.type = FrameType::kSdoClientAbort,
     .name = "SDO_CLIENT_ABORT",
     .message_name = "SDO_CLIENT",
     .id_base = kIdSdoClientToServerBase,
     .plus_node = true,
     .min_len = 8,
     .max_len = 8,
     .direction = Direction::kAcuToNode,
     .roles = kRoleAllNodes,
     .mux_value = kCsAbort,
     .reference = "CiA 301, SDO abort transfer",
     .description = "the client aborts a transfer",
     .signals = kSdoClientAbortSignals},
    {.type = FrameType::kSdoUploadResponse,
     .name = "SDO_UPLOAD_RESPONSE",
     .message_name = "SDO_SERVER",
     .id_base = kIdSdoServerToClientBase,
     .plus_node = true,
     .min_len = 8,
     .max_len = 8,
     .direction = Direction::kNodeToAcu,
     .roles = kRoleAllNodes,
     .mux_value = kScsInitiateUpload,
     .reference = "CiA 301, SDO expedited upload",
     .description = "expedited upload response carrying 1..4 bytes of the object",
     .signals = kSdoUploadResponseSignals},
    {.type = FrameType::kSdoDownloadResponse,
     .name = "SDO_DOWNLOAD_RESPONSE",
     .message_name = "SDO_SERVER",
     .id_base = kIdSdoServerToClientBase,
     .plus_node = true,
     .min_len = 8,
     .max_len = 8,
     .direction = Direction::kNodeToAcu,
     .roles = kRoleAllNodes,
     .mux_value = kScsInitiateDownload,
     .reference = "CiA 301, SDO download",
     .description = "download confirmed; bytes 4..7 reserved",
     .signals = kSdoDownloadResponseSignals},
    {.type = FrameType::kSdoServerAbort,
     .name = "SDO_SERVER_ABORT",
     .message_name = "SDO_SERVER",
     .id_base = kIdSdoServerToClientBase,
     .plus_node = true,
     .min_len = 8,
     .max_len = 8,
     .direction = Direction::kNodeToAcu,
     .roles = kRoleAllNodes,
     .mux_value = kCsAbort,
     .reference = "CiA 301, SDO abort transfer",
     .description = "the server refuses or aborts a transfer",
     .signals = kSdoServerAbortSignals},
    {.type = FrameType::kEncoderPosition,
     .name = "ENCODER_POSITION",
     .message_name = "POSITION",
     .id_base = kIdTpdo1Base,
     .plus_node = true,
     .min_len = 4,
     .max_len = 4,
     .direction = Direction::kNodeToAcu,
     .roles = kRoleEncoders,
     .cycle_ms = 10,
     .reference = "CiA 406 (TPDO1)",
     .description = "encoder TPDO1, transmission type 254 on the encoder's own 10 ms timer "
                    "(0x6200), so its phase drifts against SYNC",
     .signals = kEncoderPositionSignals},
    {.type = FrameType::kDriveCommand,
     .name = "DRIVE_COMMAND",
     .message_name = "COMMAND",
     .id_base = kIdRpdo1Base,
     .plus_node = true,
     .min_len = 6,
     .max_len = 6,
     .direction = Direction::kAcuToNode,
     .roles = kRoleDrives,
     .cycle_ms = 10,
     .reference = "CiA 402 (RPDO1)",
     .description = "drive RPDO1 in cyclic synchronous position mode; a missing RPDO (timeout) "
                    "makes the drive quick-stop",
     .signals = kDriveCommandSignals},
    {.type = FrameType::kDriveStatus,
     .name = "DRIVE_STATUS",
     .message_name = "STATUS",
     .id_base = kIdTpdo1Base,
     .plus_node = true,
     .min_len = 6,
     .max_len = 6,
     .direction = Direction::kNodeToAcu,
     .roles = kRoleDrives,
     .cycle_ms = 10,
     .reference = "CiA 402 (TPDO1)",
     .description = "drive TPDO1, transmission type 1: sent after every SYNC",
     .signals = kDriveStatusSignals},
    {.type = FrameType::kDriveVelocity,
     .name = "DRIVE_VELOCITY",
     .message_name = "VELOCITY",
     .id_base = kIdTpdo2Base,
     .plus_node = true,
     .min_len = 8,
     .max_len = 8,
     .direction = Direction::kNodeToAcu,
     .roles = kRoleDrives,
     .cycle_ms = 10,
     .reference = "CiA 402 (TPDO2)",
     .description = "drive TPDO2, transmission type 1: sent after every SYNC",
     .signals = kDriveVelocitySignals},
    {.type = FrameType::kReceiverLevel,
     .name = "RECEIVER_LEVEL",
     .message_name = "LEVEL",
     .id_base = kIdTpdo1Base,
     .plus_node = true,
     .min_len = 6,
     .max_len = 6,
     .direction = Direction::kNodeToAcu,
     .roles = kRoleReceiver,
     .cycle_ms = 10,
     .reference = "CiA 301 (TPDO1), manufacturer-specific objects 0x2100..0x2103",
     .description = "tracking receiver TPDO1, transmission type n = 1..240 (default 1): one "
                    "measurement sent after every n-th SYNC",
     .signals = kReceiverLevelSignals},
}};

constexpr const FrameSpec& frame_spec(FrameType type) noexcept {
  return kFrameTable[static_cast<std::size_t>(type)];
}

/// The signal of a frame type by name, at compile time: a misspelt name does not compile.
consteval const SignalSpec& signal_of(FrameType type, std::string_view name) {
  for (const SignalSpec& s : frame_spec(type).signals) {
    if (s.name == name) return s;
  }
  throw "signal_of: no such signal";  // not a constant expression: a compile error
}

/// Text that a DBC file can quote: printable ASCII without '"' (DBC has no escapes, and its
/// readers disagree on the encoding).
constexpr bool dbc_safe(std::string_view text) noexcept {
  for (char c : text) {
    if (c < 0x20 || c > 0x7E || c == '"') return false;
  }
  return true;
}

/// Checks the table's invariants; returns an empty view, or what is wrong. Checked at compile
/// time below, and printed by the tests if that check is ever removed.
constexpr std::string_view frame_table_error() noexcept {
  for (std::size_t i = 0; i < kFrameTable.size(); ++i) {
    const FrameSpec& f = kFrameTable[i];
    if (static_cast<std::size_t>(f.type) != i) return "a frame is out of FrameType order";
    if (f.min_len > f.max_len || f.max_len > 8) return "a frame has a bad length range";
    if (f.signals.empty()) return "a frame has no signals";
    if (f.plus_node != (f.direction != Direction::kAcuBroadcast)) {
      return "only broadcast frames have fixed identifiers";
    }
    if ((f.id_base & ~kFunctionCodeMask) != 0) return "an id base has node bits set";
    std::uint64_t used = 0;
    for (const SignalSpec& s : f.signals) {
      if (s.length_bits == 0 || s.start_bit + s.length_bits > 8 * f.max_len) {
        return "a signal lies outside its frame";
      }
      const std::uint64_t bits = (s.length_bits == 64 ? ~0ull : ((1ull << s.length_bits) - 1))
                                 << s.start_bit;
      if ((used & bits) != 0) return "two signals of a frame overlap";
      used |= bits;
      if (s.min > s.max || !(s.scale > 0.0)) return "a signal has min > max or scale <= 0";
      const double raw_span = static_cast<double>(bits >> s.start_bit);  // 2^len - 1
      const double raw_min = s.is_signed ? -(raw_span + 1.0) / 2.0 : 0.0;
      const double raw_max = s.is_signed ? (raw_span - 1.0) / 2.0 : raw_span;
      if (s.min < raw_min * s.scale + s.offset || s.max > raw_max * s.scale + s.offset) {
        return "a signal's [min, max] exceeds what its bits can hold";
      }
      for (std::string_view text : {s.name, s.unit, s.description}) {
        if (!dbc_safe(text)) return "a quote or non-ASCII character in a signal's text";
      }
      for (const ValueName& v : s.values) {
        if (!dbc_safe(v.name) || !dbc_safe(v.description)) return "a bad character in a value";
      }
    }
    if (f.mux_value >= 0 && (f.signals[0].start_bit != 5 || f.signals[0].length_bits != 3)) {
      return "a multiplexed frame's signal 0 is not the SDO command specifier";
    }
    for (const FrameSpec& g : kFrameTable) {
      if (&g == &f || g.message_name != f.message_name) continue;
      if (f.mux_value < 0 || g.mux_value < 0) return "frames share a message name unmultiplexed";
      if (g.id_base != f.id_base) return "one message name on two id bases";
      if (g.mux_value == f.mux_value) return "two frame types share a multiplexor value";
      if (g.signals[0].name != f.signals[0].name) return "one message with two multiplexors";
    }
    for (std::string_view text : {f.name, f.message_name, f.description, f.reference}) {
      if (!dbc_safe(text)) return "a quote or non-ASCII character in a frame's text";
    }
  }
  return {};
}
static_assert(frame_table_error().empty(), "frame table inconsistent: see frame_table_error()");

}  // namespace zenith::can
