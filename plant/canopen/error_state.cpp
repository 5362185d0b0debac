#include "plant/canopen/error_state.hpp"

namespace zenith::plant::canopen {

std::uint8_t error_register_bits(std::uint16_t error_code) noexcept {
  if (error_code == 0) return 0;
  std::uint8_t bits = kErrorRegisterGeneric;
  switch (error_code >> 12) {
    case 0x2:
      bits |= kErrorRegisterCurrent;
      break;
    case 0x3:
      bits |= kErrorRegisterVoltage;
      break;
    case 0x4:
      bits |= kErrorRegisterTemperature;
      break;
    default:
      break;
  }
  const unsigned high_byte = error_code >> 8;
  if (high_byte == 0x81 || high_byte == 0x82) bits |= kErrorRegisterCommunication;
  if (high_byte == 0xFF) bits |= kErrorRegisterManufacturer;
  return bits;
}

bool ErrorState::raise(std::uint16_t error_code) noexcept {
  if (error_code == 0 || is_active(error_code)) return false;
  if (count_ < kMaxActive) {
    active_[count_++] = error_code;
  } else {
    active_[kMaxActive - 1] = error_code;  // full: the newest replaces the last, still reported
  }
  return true;
}

bool ErrorState::clear(std::uint16_t error_code) noexcept {
  for (std::size_t i = 0; i < count_; ++i) {
    if (active_[i] != error_code) continue;
    for (std::size_t j = i + 1; j < count_; ++j) active_[j - 1] = active_[j];
    --count_;
    return true;
  }
  return false;
}

bool ErrorState::is_active(std::uint16_t error_code) const noexcept {
  for (std::size_t i = 0; i < count_; ++i) {
    if (active_[i] == error_code) return true;
  }
  return false;
}

std::uint8_t ErrorState::error_register() const noexcept {
  std::uint8_t reg = 0;
  for (std::size_t i = 0; i < count_; ++i) reg |= error_register_bits(active_[i]);
  return reg;
}

}  // namespace zenith::plant::canopen
