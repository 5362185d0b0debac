// What a decoder found wrong with a frame. Decoders never throw and never read past `len`;
// they return a DecodeResult and leave their output untouched unless the status is kOk.
#pragma once

#include <cstdint>
#include <string_view>

namespace zenith::can {

enum class DecodeStatus : std::uint8_t {
  kOk,
  kWrongId,      ///< not this frame type's identifier: function code, node range, extended or
                 ///< error frame
  kWrongLength,  ///< data length outside what CANopen fixes for this frame (or len > 8)
  kBadValue,     ///< a field holds a value the frame type does not allow (see DecodeResult::byte)
  kUnsupported,  ///< valid CANopen that Zenith does not use: remote requests (RTR), segmented
                 ///< and block SDO transfers
};

/// "ok", "wrong_id", "wrong_length", "bad_value", "unsupported".
std::string_view to_string(DecodeStatus status) noexcept;

struct DecodeResult {
  DecodeStatus status = DecodeStatus::kOk;
  std::int8_t byte = -1;  ///< kBadValue: index of the first offending data byte; otherwise -1

  constexpr bool ok() const noexcept { return status == DecodeStatus::kOk; }
  bool operator==(const DecodeResult&) const = default;
};

}  // namespace zenith::can
