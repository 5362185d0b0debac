#include "controller/tracking/boresight_history.hpp"

namespace zenith::ctl::tracking {

void BoresightHistory::push(std::int64_t t_ns, const Vec2& offset_rad) noexcept {
  if (size_ > 0 && t_ns <= nth_newest(0).t_ns) return;
  entries_[head_] = {t_ns, offset_rad};
  head_ = (head_ + 1) % kCapacity;
  if (size_ < kCapacity) ++size_;
}

std::optional<Vec2> BoresightHistory::at(std::int64_t t_ns) const noexcept {
  if (size_ == 0) return std::nullopt;
  if (t_ns >= nth_newest(0).t_ns) return nth_newest(0).offset_rad;
  for (std::size_t k = 1; k < size_; ++k) {
    const Entry& older = nth_newest(k);
    if (older.t_ns <= t_ns) {
      const Entry& newer = nth_newest(k - 1);
      const double w =
          static_cast<double>(t_ns - older.t_ns) / static_cast<double>(newer.t_ns - older.t_ns);
      return older.offset_rad + w * (newer.offset_rad - older.offset_rad);
    }
  }
  return std::nullopt;
}

}  // namespace zenith::ctl::tracking
