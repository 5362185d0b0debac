// SYNC (0x080), CiA 301: no data, or a 1-byte counter 1..240 when the producer's counter
// overflow value (0x1019) is set.
#pragma once

#include <cstdint>

#include "can_frames/bus/can_frame.hpp"
#include "can_frames/frames/decode_status.hpp"

namespace zenith::can {

inline constexpr std::uint8_t kMaxSyncCounter = 240;

struct Sync {
  std::uint8_t counter = 0;  ///< 1..240; 0: no counter (a frame without data)
  bool operator==(const Sync&) const = default;
};

/// len 0 when counter is 0, else len 1.
CanFrame encode(const Sync& sync) noexcept;
/// len 0 or 1; a counter byte outside 1..240 is kBadValue.
DecodeResult decode(const CanFrame& frame, Sync& out) noexcept;

}  // namespace zenith::can
