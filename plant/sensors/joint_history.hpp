// A short history of the three upper joint angles, one sample per physics step, for the encoder
// models: an encoder transmits at t the angle it sampled at t - latency, and the physics has
// already stepped past that instant. The physics pushes (t_ns, beta_rad) after every step; the
// encoders read it, linearly interpolated in time. Fixed capacity (a ring), no allocation.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace zenith::plant {

inline constexpr int kHistoryLegs = 3;
using LegAngles = std::array<double, kHistoryLegs>;  ///< one angle per leg, rad

class JointHistory {
 public:
  /// 256 samples: 256 ms at the default 1 kHz, far more than any encoder latency (< 10 ms).
  static constexpr std::size_t kCapacity = 256;

  /// Appends a sample. Times must not decrease; a sample at the newest time replaces it. The
  /// oldest sample is dropped when full.
  void push(std::int64_t t_ns, const LegAngles& angles_rad) noexcept;
  void clear() noexcept { size_ = 0; }

  bool empty() const noexcept { return size_ == 0; }
  std::size_t size() const noexcept { return size_; }
  std::int64_t oldest_ns() const noexcept;  ///< precondition: !empty()
  std::int64_t newest_ns() const noexcept;  ///< precondition: !empty()

  /// Angle of `leg` at t_ns, linearly interpolated between the samples around it. Before the
  /// oldest sample: the oldest value; after the newest: the newest value (no extrapolation: an
  /// encoder cannot sample the future, so the caller steps the physics up to t first). NaN when
  /// empty.
  double angle_rad(int leg, std::int64_t t_ns) const noexcept;

 private:
  struct Sample {
    std::int64_t t_ns = 0;
    LegAngles angles_rad{};
  };
  const Sample& from_newest(std::size_t back) const noexcept;

  std::array<Sample, kCapacity> ring_{};
  std::size_t head_ = 0;  // index of the newest sample
  std::size_t size_ = 0;
};

}  // namespace zenith::plant
