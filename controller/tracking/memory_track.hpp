// Step track's memory: the corrections it accepted, with their times, fitted by a straight line
// per axis over the last memory_window_s (least squares). While the signal is faded or lost the
// step track follows the line, for at most step_memory_time_s after its last fix; past that it
// holds the line's value there. Over a 10-minute fade, a geostationary satellite's daily
// figure-of-eight is a line to within a few millidegrees.
#pragma once

#include <array>
#include <cstdint>

#include "controller/kinematics/boresight.hpp"
#include "controller/tracking/tracking_config.hpp"

namespace zenith::ctl::tracking {

class MemoryTrack {
 public:
  static constexpr std::size_t kCapacity = 512;  ///< fixes kept (older ones leave the fit)

  explicit MemoryTrack(const TrackingConfig& config) noexcept;

  void clear() noexcept;
  /// A fix: the correction the step track stands on at t. Refits the line.
  void add(std::int64_t t_ns, const Vec2& correction_rad) noexcept;
  /// The line at t (at most memory time after the last fix); the last fix when too few fixes
  /// span the window for a slope; zero before any.
  Vec2 predict(std::int64_t t_ns) const noexcept;
  bool expired(std::int64_t t_ns) const noexcept;
  std::size_t size() const noexcept { return size_; }

 private:
  void refit() noexcept;

  struct Fix {
    std::int64_t t_ns = 0;
    Vec2 correction_rad = Vec2::Zero();
  };
  std::int64_t window_ns_;
  std::int64_t memory_ns_;
  std::array<Fix, kCapacity> fixes_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  // The line: value at t_ref and slope.
  std::int64_t t_ref_ns_ = 0;
  Vec2 value_rad_ = Vec2::Zero();
  Vec2 slope_rad_s_ = Vec2::Zero();
};

}  // namespace zenith::ctl::tracking
