// Ring of joint-angle samples with linear interpolation in time.
#include "plant/sensors/joint_history.hpp"

#include <limits>

namespace zenith::plant {

void JointHistory::push(std::int64_t t_ns, const LegAngles& angles_rad) noexcept {
  if (size_ > 0 && t_ns <= ring_[head_].t_ns) {
    // Same instant (or, defensively, time going back): replace the newest sample.
    ring_[head_] = {ring_[head_].t_ns, angles_rad};
    return;
  }
  head_ = size_ == 0 ? 0 : (head_ + 1) % kCapacity;
  ring_[head_] = {t_ns, angles_rad};
  if (size_ < kCapacity) ++size_;
}

const JointHistory::Sample& JointHistory::from_newest(std::size_t back) const noexcept {
  return ring_[(head_ + kCapacity - back) % kCapacity];
}

std::int64_t JointHistory::oldest_ns() const noexcept { return from_newest(size_ - 1).t_ns; }

std::int64_t JointHistory::newest_ns() const noexcept { return ring_[head_].t_ns; }

double JointHistory::angle_rad(int leg, std::int64_t t_ns) const noexcept {
  if (size_ == 0 || leg < 0 || leg >= kHistoryLegs) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const auto k = static_cast<std::size_t>(leg);
  const Sample* later = &ring_[head_];
  if (t_ns >= later->t_ns) return later->angles_rad[k];
  // Latencies are a few samples: walk back from the newest.
  for (std::size_t back = 1; back < size_; ++back) {
    const Sample& earlier = from_newest(back);
    if (earlier.t_ns <= t_ns) {
      const double span = static_cast<double>(later->t_ns - earlier.t_ns);
      const double w = static_cast<double>(t_ns - earlier.t_ns) / span;
      return earlier.angles_rad[k] + w * (later->angles_rad[k] - earlier.angles_rad[k]);
    }
    later = &earlier;
  }
  return later->angles_rad[k];  // older than the oldest sample
}

}  // namespace zenith::plant
