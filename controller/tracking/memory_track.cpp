#include "controller/tracking/memory_track.hpp"

#include <algorithm>
#include <cmath>

namespace zenith::ctl::tracking {
namespace {
// A slope from fixes spanning less than this is noise, not motion.
constexpr double kMinSpanS = 60.0;
}  // namespace

MemoryTrack::MemoryTrack(const TrackingConfig& config) noexcept
    : window_ns_(std::llround(config.memory_window_s * 1e9)),
      memory_ns_(std::llround(config.step_memory_time_s * 1e9)) {}

void MemoryTrack::clear() noexcept {
  size_ = head_ = 0;
  value_rad_.setZero();
  slope_rad_s_.setZero();
}

void MemoryTrack::add(std::int64_t t_ns, const Vec2& correction_rad) noexcept {
  fixes_[head_] = {t_ns, correction_rad};
  head_ = (head_ + 1) % kCapacity;
  size_ = std::min(size_ + 1, kCapacity);
  refit();
}

void MemoryTrack::refit() noexcept {
  const Fix& newest = fixes_[(head_ + kCapacity - 1) % kCapacity];
  t_ref_ns_ = newest.t_ns;
  // Sums of the fixes inside the window, times relative to the newest (s).
  double n = 0.0, st = 0.0, stt = 0.0;
  Vec2 sy = Vec2::Zero(), sty = Vec2::Zero();
  double oldest_s = 0.0;
  for (std::size_t k = 0; k < size_; ++k) {
    const Fix& f = fixes_[(head_ + kCapacity - 1 - k) % kCapacity];
    if (t_ref_ns_ - f.t_ns > window_ns_) break;
    const double t = static_cast<double>(f.t_ns - t_ref_ns_) * 1e-9;
    n += 1.0;
    st += t;
    stt += t * t;
    sy += f.correction_rad;
    sty += t * f.correction_rad;
    oldest_s = t;
  }
  const double det = n * stt - st * st;
  if (-oldest_s < kMinSpanS || !(det > 0.0)) {
    value_rad_ = newest.correction_rad;
    slope_rad_s_.setZero();
    return;
  }
  slope_rad_s_ = (n * sty - st * sy) / det;
  value_rad_ = (sy - slope_rad_s_ * st) / n;  // the line at t = 0, the newest fix
}

Vec2 MemoryTrack::predict(std::int64_t t_ns) const noexcept {
  if (size_ == 0) return Vec2::Zero();
  const std::int64_t ahead_ns = std::clamp<std::int64_t>(t_ns - t_ref_ns_, 0, memory_ns_);
  return value_rad_ + slope_rad_s_ * (static_cast<double>(ahead_ns) * 1e-9);
}

bool MemoryTrack::expired(std::int64_t t_ns) const noexcept {
  return size_ == 0 || t_ns - t_ref_ns_ > memory_ns_;
}

}  // namespace zenith::ctl::tracking
