// Test double of the tracking receiver at the tracker's seam (the plant's RF model sits behind
// CANopen; this sits behind the same numbers, in process): a beacon at a direction of the mount
// frame, an antenna pattern, a fade, noise from a seeded generator, loss of lock below a
// threshold, and the receiver's latency. A measurement received at a SYNC holds the level of the
// boresight `latency_ns` before it. Deterministic; nothing allocates after construction.
#pragma once

#include <array>
#include <cstdint>
#include <random>

#include "controller/kinematics/boresight.hpp"
#include "controller/tracking/tracking_io.hpp"

namespace zenith::ctl::tracking {

enum class BeamPattern : std::uint8_t {
  kGaussian,  ///< −12 (θ/θ3dB)² dB, no sidelobes (the tracker's own model)
  kAiry,  ///< uniform circular aperture, [2 J1(u)/u]², u = 3.2327 θ/θ3dB: sidelobes at −17.6 dB
};

struct BeamModelParams {
  double beamwidth_rad = deg_to_rad(1.458);
  BeamPattern pattern = BeamPattern::kAiry;
  double peak_dbm = -60.0;          ///< level on the beacon
  double floor_db = -45.0;          ///< the pattern's nulls go no lower
  double noise_db = 0.05;           ///< 1σ per measurement
  double lock_threshold_dbm = -85;  ///< below it: no lock, level invalid
  double cn0_at_peak_dbhz = 75.0;
  std::int64_t latency_ns = 20'000'000;
  std::uint64_t seed = 1;
};

class BeamModel {
 public:
  explicit BeamModel(const BeamModelParams& params);

  /// Pattern gain at an off-axis angle, dB (0 on the axis).
  double gain_db(double off_axis_rad) const noexcept;

  void set_beacon(const Vec3& beacon) noexcept { beacon_ = beacon; }
  void set_fade_db(double fade_db) noexcept { fade_db_ = fade_db; }
  /// The receiver loses lock regardless of the level (a forced loss).
  void set_lock_lost(bool lost) noexcept { lock_lost_ = lost; }
  const Vec3& beacon() const noexcept { return beacon_; }

  /// Loss on the beacon of a boresight, dB (≥ 0, no noise, no fade).
  double loss_db(const Vec3& boresight) const noexcept;
  /// Records the level of `boresight` at t and returns the measurement received at t: the level
  /// of the boresight latency_ns earlier (none before the first such instant).
  ReceiverMeasurement measure(std::int64_t t_ns, const Vec3& boresight) noexcept;

 private:
  struct Taken {
    std::int64_t t_ns = 0;
    double level_dbm = 0.0;
    bool locked = false;
  };
  static constexpr std::size_t kDelayLine = 256;

  BeamModelParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_;
  Vec3 beacon_ = Vec3::UnitZ();
  double fade_db_ = 0.0;
  bool lock_lost_ = false;
  std::array<Taken, kDelayLine> taken_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace zenith::ctl::tracking
