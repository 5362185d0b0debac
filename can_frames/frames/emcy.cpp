#include "can_frames/frames/emcy.hpp"

#include "can_frames/frames/frame_check.hpp"
#include "can_frames/frames/frame_table.hpp"

namespace zenith::can {
namespace {
constexpr const FrameSpec& kEmcy = frame_spec(FrameType::kEmergency);
constexpr const SignalSpec& kErrorCode = signal_of(FrameType::kEmergency, "error_code");
constexpr const SignalSpec& kErrorRegister = signal_of(FrameType::kEmergency, "error_register");
constexpr const SignalSpec& kManufacturer = signal_of(FrameType::kEmergency, "manufacturer_data");
static_assert(kManufacturer.length_bits == 8 * 5);
}  // namespace

CanFrame encode(const Emergency& emcy) noexcept {
  CanFrame f = detail::frame_for(kEmcy, emcy.node);
  put_raw(f, kErrorCode, emcy.error_code);
  put_raw(f, kErrorRegister, emcy.error_register);
  std::uint64_t manufacturer = 0;
  for (int i = 0; i < 5; ++i) {
    manufacturer |= static_cast<std::uint64_t>(emcy.manufacturer_data[i]) << (8 * i);
  }
  put_raw(f, kManufacturer, manufacturer);
  return f;
}

DecodeResult decode(const CanFrame& frame, Emergency& out) noexcept {
  std::uint8_t node = 0;
  const DecodeResult r = detail::check_frame(frame, kEmcy, node);
  if (!r.ok()) return r;
  out.node = node;
  out.error_code = static_cast<std::uint16_t>(get_raw(frame, kErrorCode));
  out.error_register = static_cast<std::uint8_t>(get_raw(frame, kErrorRegister));
  const std::uint64_t manufacturer = get_raw(frame, kManufacturer);
  for (int i = 0; i < 5; ++i) {
    out.manufacturer_data[i] = static_cast<std::uint8_t>(manufacturer >> (8 * i));
  }
  return r;
}

}  // namespace zenith::can
