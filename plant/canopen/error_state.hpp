// The errors a node has active, for its EMCY producer (CiA 301): an EMCY goes out when an error
// appears, and the 'error reset' EMCY (code 0x0000) when the last one clears. The error register
// 0x1001 is derived from the active codes, so it cannot disagree with them.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace zenith::plant::canopen {

/// Error register bits (0x1001).
inline constexpr std::uint8_t kErrorRegisterGeneric = 0x01;
inline constexpr std::uint8_t kErrorRegisterCurrent = 0x02;
inline constexpr std::uint8_t kErrorRegisterVoltage = 0x04;
inline constexpr std::uint8_t kErrorRegisterTemperature = 0x08;
inline constexpr std::uint8_t kErrorRegisterCommunication = 0x10;
inline constexpr std::uint8_t kErrorRegisterManufacturer = 0x80;

/// The register bits an error code sets, by its CiA 301 class: generic always, plus current
/// (0x2xxx), voltage (0x3xxx), temperature (0x4xxx), communication (0x81xx, 0x82xx) or
/// manufacturer (0xFFxx). 0x0000 sets none.
std::uint8_t error_register_bits(std::uint16_t error_code) noexcept;

class ErrorState {
 public:
  static constexpr std::size_t kMaxActive = 8;

  /// Records an error; false when it was already active (no new EMCY is due).
  bool raise(std::uint16_t error_code) noexcept;
  /// Clears an error; false when it was not active.
  bool clear(std::uint16_t error_code) noexcept;
  void clear_all() noexcept { count_ = 0; }

  bool is_active(std::uint16_t error_code) const noexcept;
  std::size_t active_count() const noexcept { return count_; }
  /// 0x1001: the OR of the active codes' bits.
  std::uint8_t error_register() const noexcept;

 private:
  std::array<std::uint16_t, kMaxActive> active_{};
  std::size_t count_ = 0;
};

}  // namespace zenith::plant::canopen
