// Emergency (EMCY, 0x080 + node), CiA 301: error code, error register, 5 manufacturer bytes.
#pragma once

#include <array>
#include <cstdint>

#include "can_frames/bus/can_frame.hpp"
#include "can_frames/frames/decode_status.hpp"

namespace zenith::can {

inline constexpr std::uint16_t kEmcyErrorReset = 0x0000;  ///< "error reset or no error"

struct Emergency {
  std::uint8_t node = 1;  ///< producer, 1..127
  std::uint16_t error_code = kEmcyErrorReset;
  std::uint8_t error_register = 0;  ///< object 0x1001
  std::array<std::uint8_t, 5> manufacturer_data{};
  bool operator==(const Emergency&) const = default;
};

/// len 8: error code (u16), error register (u8), manufacturer bytes 3..7.
CanFrame encode(const Emergency& emcy) noexcept;
/// len must be 8; every value is allowed.
DecodeResult decode(const CanFrame& frame, Emergency& out) noexcept;

}  // namespace zenith::can
