// SDO expedited transfers (CiA 301): requests from the ACU (client) on 0x600 + node, responses
// from the node (server) on 0x580 + node, always 8 bytes:
//   byte 0      command: specifier (bits 7..5), n (3..2), e (1), s (0); bit 4 reserved
//   bytes 1..2  index, little-endian;  byte 3 sub-index
//   bytes 4..7  data (expedited, 1..4 bytes), or the abort code, or reserved
// Segmented and block transfers are not supported (the decoders say kUnsupported); Zenith only
// configures nodes with objects of up to 4 bytes. Reserved bits and bytes are ignored on decode
// and written as zero.
#pragma once

#include <cstdint>

#include "can_frames/bus/can_frame.hpp"
#include "can_frames/frames/decode_status.hpp"
#include "can_frames/frames/sdo_abort_codes.hpp"

namespace zenith::can {

inline constexpr std::uint8_t kSdoMaxExpeditedBytes = 4;

enum class SdoChannel : std::uint8_t {
  kClientToServer,  ///< 0x600 + node: requests, and aborts from the ACU
  kServerToClient,  ///< 0x580 + node: responses, and aborts from the node
};

/// Expedited data of a download request or an upload response.
///   size_bytes 1..4: s = 1, n = 4 - size_bytes; bytes past the size decode as zero.
///   size_bytes 0: s = 0, the size is not indicated; all 4 data bytes are carried.
struct SdoDownloadRequest {
  std::uint8_t node = 1;  ///< server, 1..127
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  std::uint8_t size_bytes = 4;
  std::uint32_t value = 0;  ///< little-endian data; only the low size_bytes bytes are sent
  bool operator==(const SdoDownloadRequest&) const = default;
};

struct SdoUploadRequest {
  std::uint8_t node = 1;
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  bool operator==(const SdoUploadRequest&) const = default;
};

struct SdoUploadResponse {
  std::uint8_t node = 1;
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  std::uint8_t size_bytes = 4;  ///< as in SdoDownloadRequest
  std::uint32_t value = 0;
  bool operator==(const SdoUploadResponse&) const = default;
};

struct SdoDownloadResponse {
  std::uint8_t node = 1;
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  bool operator==(const SdoDownloadResponse&) const = default;
};

/// Abort, from either side; `code` is one of SdoAbortCode or any other 32-bit code.
struct SdoAbort {
  std::uint8_t node = 1;
  SdoChannel channel = SdoChannel::kServerToClient;
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  std::uint32_t code = static_cast<std::uint32_t>(SdoAbortCode::kGeneralError);
  bool operator==(const SdoAbort&) const = default;
};

// Encoders take in-range fields (node 1..127, size_bytes 0..4). Decoders check id, length 8 and
// the command byte: another valid specifier is kBadValue at byte 0, e = 0 (a segmented
// transfer) is kUnsupported. They write `out` only on kOk.

/// Command byte 0x23 (4 bytes), 0x27 (3), 0x2B (2), 0x2F (1), 0x22 (size not indicated).
CanFrame encode(const SdoDownloadRequest& request) noexcept;
DecodeResult decode(const CanFrame& frame, SdoDownloadRequest& out) noexcept;

/// Command byte 0x40.
CanFrame encode(const SdoUploadRequest& request) noexcept;
DecodeResult decode(const CanFrame& frame, SdoUploadRequest& out) noexcept;

/// Command byte 0x43 (4 bytes), 0x47, 0x4B, 0x4F (1), 0x42 (size not indicated).
CanFrame encode(const SdoUploadResponse& response) noexcept;
DecodeResult decode(const CanFrame& frame, SdoUploadResponse& out) noexcept;

/// Command byte 0x60.
CanFrame encode(const SdoDownloadResponse& response) noexcept;
DecodeResult decode(const CanFrame& frame, SdoDownloadResponse& out) noexcept;

/// Command byte 0x80, on either channel; decode takes both and sets out.channel.
CanFrame encode(const SdoAbort& abort) noexcept;
DecodeResult decode(const CanFrame& frame, SdoAbort& out) noexcept;

}  // namespace zenith::can
