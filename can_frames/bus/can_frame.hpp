// A classic CAN frame (CAN 2.0, up to 8 data bytes) as Zenith passes it around, and the frame
// with its receive timestamp. Plain values, no allocation: they cross the 10 ms path.
#pragma once

#include <array>
#include <cstdint>

namespace zenith::can {

inline constexpr std::uint32_t kStandardIdMask = 0x7FF;
inline constexpr std::uint32_t kExtendedIdMask = 0x1FFFFFFF;

/// Frame flags.
inline constexpr std::uint8_t kFlagRtr = 0x1;       ///< remote transmission request
inline constexpr std::uint8_t kFlagExtended = 0x2;  ///< 29-bit identifier
inline constexpr std::uint8_t kFlagError = 0x4;     ///< error frame (id carries the error class)

struct CanFrame {
  std::uint32_t id = 0;  ///< 11-bit, or 29-bit with kFlagExtended
  std::uint8_t len = 0;  ///< data length code, 0..8
  std::uint8_t flags = 0;
  std::array<std::uint8_t, 8> data{};

  bool operator==(const CanFrame&) const = default;
};

/// True when id, length and flags are consistent (an 11-bit id fits, len ≤ 8).
constexpr bool is_valid(const CanFrame& f) noexcept {
  if (f.len > 8) return false;
  const std::uint32_t mask = (f.flags & kFlagExtended) ? kExtendedIdMask : kStandardIdMask;
  return (f.id & ~mask) == 0;
}

/// A received frame with its receive timestamp on the bus clock (ns): CLOCK_MONOTONIC in real
/// time (kernel or daemon timestamp), virtual time on the built-in bus in lockstep.
struct TimedFrame {
  CanFrame frame;
  std::int64_t t_ns = 0;
  /// Our own frame echoed back (BusOptions::receive_own_frames): SocketCAN's MSG_CONFIRM, the
  /// built-in bus's own-frame flag. Its t_ns is when it was on the bus.
  bool own = false;
  /// With own: our frame withdrawn by Bus::abort_pending before it started; it never went on
  /// the bus (t_ns: when it was withdrawn).
  bool aborted = false;
};

}  // namespace zenith::can
