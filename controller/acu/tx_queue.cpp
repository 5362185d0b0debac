#include "controller/acu/tx_queue.hpp"

#include "can_frames/frames/canopen_ids.hpp"

namespace zenith::ctl {

bool is_cyclic_frame(const can::CanFrame& f) noexcept {
  if (f.flags & (can::kFlagExtended | can::kFlagRtr | can::kFlagError)) return false;
  if (f.id == can::kIdSync) return true;
  // TPDO1..4 0x180..0x4FF and RPDO1..4 0x200..0x57F (node ids 1..127).
  const std::uint16_t fc = can::function_code_of(f.id);
  return fc >= can::kIdTpdo1Base && fc <= 0x500 && can::is_node_id(can::node_of(f.id));
}

TxQueue::Push TxQueue::push(const can::CanFrame& frame) noexcept {
  const std::uint32_t key = arbitration_key(frame);
  if (is_cyclic_frame(frame)) {
    for (std::size_t i = 0; i < size_; ++i) {
      if (slots_[i].key == key) {
        slots_[i].frame = frame;
        return Push::kSuperseded;
      }
    }
  }
  return insert(frame, key, false);
}

TxQueue::Push TxQueue::push_again(const can::CanFrame& frame) noexcept {
  const std::uint32_t key = arbitration_key(frame);
  if (is_cyclic_frame(frame)) {
    for (std::size_t i = 0; i < size_; ++i) {
      if (slots_[i].key == key) return Push::kSuperseded;
    }
  }
  return insert(frame, key, true);
}

TxQueue::Push TxQueue::insert(const can::CanFrame& frame, std::uint32_t key,
                              bool before_equal) noexcept {
  if (size_ == kCapacity) return Push::kFull;
  // Behind every waiting frame that wins against it (and those that tie, unless it is older).
  std::size_t at = size_;
  while (at > 0 && (slots_[at - 1].key > key || (before_equal && slots_[at - 1].key == key))) {
    slots_[at] = slots_[at - 1];
    --at;
  }
  slots_[at] = Slot{frame, key};
  ++size_;
  return Push::kQueued;
}

void TxQueue::pop_front() noexcept {
  if (size_ == 0) return;
  for (std::size_t i = 1; i < size_; ++i) slots_[i - 1] = slots_[i];
  --size_;
}

}  // namespace zenith::ctl
