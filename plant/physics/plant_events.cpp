// Fixed-capacity event queue.
#include "plant/physics/plant_events.hpp"

namespace zenith::plant {

const char* to_string(PlantEventKind kind) noexcept {
  switch (kind) {
    case PlantEventKind::solver_failed:
      return "solver_failed";
    case PlantEventKind::solver_recovered:
      return "solver_recovered";
    case PlantEventKind::hard_stop_hit:
      return "hard_stop_hit";
    case PlantEventKind::hard_stop_left:
      return "hard_stop_left";
  }
  return "unknown";
}

void EventQueue::push(const PlantEvent& event) noexcept {
  ++recorded_;
  if (size_ == kCapacity) {
    ++dropped_;
    return;
  }
  ring_[(head_ + size_) % kCapacity] = event;
  ++size_;
}

bool EventQueue::pop(PlantEvent& event) noexcept {
  if (size_ == 0) return false;
  event = ring_[head_];
  head_ = (head_ + 1) % kCapacity;
  --size_;
  return true;
}

}  // namespace zenith::plant
