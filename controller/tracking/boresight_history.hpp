// The measured boresight offset from the reference, Log_r(b̂), of the last cycles, so that a
// level measured at an earlier instant (the receiver's latency) is paired with where the beam
// pointed then: the mount lags the commanded scan, so the commanded position would not do.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "controller/kinematics/boresight.hpp"

namespace zenith::ctl::tracking {

class BoresightHistory {
 public:
  /// 1.28 s at 10 ms cycles: more than the largest receiver latency accepted (1 s).
  static constexpr std::size_t kCapacity = 128;

  void clear() noexcept { size_ = 0; }
  /// The offset at t (times strictly increasing; an older or equal time is ignored).
  void push(std::int64_t t_ns, const Vec2& offset_rad) noexcept;
  /// Linear interpolation at t; the newest at or after it; nullopt before the oldest.
  std::optional<Vec2> at(std::int64_t t_ns) const noexcept;

 private:
  struct Entry {
    std::int64_t t_ns = 0;
    Vec2 offset_rad = Vec2::Zero();
  };
  const Entry& nth_newest(std::size_t k) const noexcept {
    return entries_[(head_ + kCapacity - 1 - k) % kCapacity];
  }
  std::array<Entry, kCapacity> entries_{};
  std::size_t head_ = 0;  ///< next slot to write
  std::size_t size_ = 0;
};

}  // namespace zenith::ctl::tracking
