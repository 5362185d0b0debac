#include "controller/canopen/pdo_output.hpp"

#include "can_frames/frames/pdo.hpp"
#include "can_frames/frames/sync.hpp"

namespace zenith::ctl::canopen {

can::CanFrame encode_drive_rpdo(std::uint8_t node, std::uint16_t controlword,
                                std::int32_t target_pu) noexcept {
  return can::encode(can::DriveCommand{node, controlword, target_pu});
}

SyncProducer::SyncProducer(std::uint8_t counter_overflow) noexcept
    : overflow_(valid_overflow(counter_overflow) ? counter_overflow : 0) {}

can::CanFrame SyncProducer::next() noexcept {
  ++sent_;
  if (overflow_ == 0) return can::encode(can::Sync{0});
  counter_ = counter_ >= overflow_ ? 1 : static_cast<std::uint8_t>(counter_ + 1);
  return can::encode(can::Sync{counter_});
}

void SyncProducer::restart() noexcept { counter_ = 0; }

}  // namespace zenith::ctl::canopen
