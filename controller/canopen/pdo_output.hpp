// Process data out: the drive RPDO1 (controlword 0x6040 + target position 0x607A in drive
// position units, docs/can-frames.md DRIVE_COMMAND) and the SYNC producer with its counter.
#pragma once

#include <cstdint>

#include "can_frames/bus/can_frame.hpp"

namespace zenith::ctl::canopen {

can::CanFrame encode_drive_rpdo(std::uint8_t node, std::uint16_t controlword,
                                std::int32_t target_pu) noexcept;

/// SYNC producer (CiA 301). Counter overflow 0 (0x1019 = 0): SYNC without data. 2..240: the
/// counter runs 1, 2, ..., overflow, 1, ... (1 and 241..255 are reserved by CiA 301).
class SyncProducer {
 public:
  explicit SyncProducer(std::uint8_t counter_overflow = 240) noexcept;
  static constexpr bool valid_overflow(std::uint8_t overflow) noexcept {
    return overflow == 0 || (overflow >= 2 && overflow <= 240);
  }
  /// The next SYNC frame.
  can::CanFrame next() noexcept;
  /// Counter of the SYNC sent last; 0 before the first, or without a counter.
  std::uint8_t last_counter() const noexcept { return counter_; }
  std::uint64_t sent() const noexcept { return sent_; }
  /// The next SYNC carries counter 1 again.
  void restart() noexcept;

 private:
  std::uint8_t overflow_;
  std::uint8_t counter_ = 0;
  std::uint64_t sent_ = 0;
};

}  // namespace zenith::ctl::canopen
