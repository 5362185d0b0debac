// The tracking receiver's signal model (docs/plant-rf.md, "Receiver"): the plant's RF physics
// behind the receiver's CANopen node. Every physics step its caller (the plant core) calls
// update(t, boresight_site): the beacon's direction, the true off-axis angle, the pattern's gain,
// the fades, scintillation, the detector's noise and the lock state go into a fixed ring, one
// entry per step. The node calls reading_at(transmit_ns): the detector's average over the window
// of averaging_time ending latency before transmit_ns.
//
//   level  = beacon_level_dbm + 20 log10 |Â| (+ an interferer's power),  Â the window average
//            of the carrier's amplitude (gain − fade − blockage + scintillation) plus the
//            detector's noise of variance N0 / (2 C T): σ_dB ≈ (10/ln 10) √(2 / (C/N0 · T));
//   C/N0   = cn0_dbhz + the same gains and losses − the rise of the noise (rain, interferer).
//
// Deterministic for a seed (one normal for scintillation and one for the noise per update,
// whatever the faults or the readings); never allocates after construction.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "plant/canopen/receiver_source.hpp"
#include "plant/rf/antenna_pattern.hpp"
#include "plant/rf/beacon.hpp"
#include "plant/rf/rf_params.hpp"
#include "plant/rf/scintillation.hpp"
#include "plant/sensors/deterministic_random.hpp"

namespace zenith::plant::rf {

/// What the RF model truly is at the last update (for the truth and the metrics).
struct RfTruth {
  std::int64_t t_ns = 0;
  Eigen::Vector3d beacon_site = Eigen::Vector3d::UnitZ();  ///< unit, ENU
  double off_axis_rad = 0.0;                               ///< between the boresight and the beacon
  double gain_db = 0.0;  ///< the pattern there, relative to the peak
  double fade_db = 0.0;  ///< rain fade now (of its ramp)
  double blockage_db = 0.0;
  double scintillation_db = 0.0;
  double level_dbm = -200.0;  ///< the carrier at the input, without the detector's noise
  double cn0_dbhz = 0.0;      ///< C / (N0 + I0)
  bool locked = false;
  bool interference = false;
};

class ReceiverModel final : public canopen::ReceiverSource {
 public:
  /// Rain's medium temperature (ITU-R P.618): the sky noise a fade of A dB adds is
  /// kRainTemperatureK (1 − 10^(−A/10)).
  static constexpr double kRainTemperatureK = 275.0;

  /// `seed`: the model's own random stream (the plant derives it from its seed); `step_ns`: the
  /// physics step, which sizes the history for the longest window and latency.
  ReceiverModel(const RfConfig& config, std::uint64_t seed, std::int64_t step_ns);

  /// One physics step at t_ns (increasing; a repeated or earlier time is ignored) with the
  /// true boresight in the site frame (unit). Never allocates or throws.
  void update(std::int64_t t_ns, const Eigen::Vector3d& boresight_site) noexcept;

  /// The detector's output over [t − latency − T, t − latency]; before the first update the
  /// default reading. Never allocates or throws.
  canopen::ReceiverReading reading_at(std::int64_t transmit_ns) noexcept override;

  // The node's objects.
  /// 0x2110, ms, clamped to 1..kMaxAveragingTimeMs; applies to the next reading.
  void set_averaging_time_ms(std::int64_t ms) noexcept;
  std::int64_t averaging_time_ms() const noexcept { return averaging_ns_ / 1'000'000; }
  /// 0x2111; applies from the next update.
  void set_lock_threshold_dbhz(double dbhz) noexcept { lock_threshold_dbhz_ = dbhz; }
  double lock_threshold_dbhz() const noexcept { return lock_threshold_dbhz_; }

  // Fault inputs (the fault timeline's), each from the next update on.
  /// Rain: the fade ramps linearly from its value at start_ns to depth_db over ramp_ns (0: a
  /// step); the C/N0 falls by the fade and by the sky noise it adds. depth 0 ends a fade.
  void set_fade(std::int64_t start_ns, double depth_db, std::int64_t ramp_ns) noexcept;
  /// Something in the beam: a drop of depth_db on level and C/N0 at once (0: clear).
  void set_blockage_db(double depth_db) noexcept { blockage_db_ = depth_db; }
  /// A second carrier in the detector's band, level_db relative to the clear-sky beacon: it
  /// adds its power to the level and I0 = I / if_bandwidth_hz to the noise.
  void set_interference_db(double level_db) noexcept;
  void clear_interference() noexcept { interference_rel_ = 0.0; }
  /// While set the receiver is out of lock; released, it reacquires as after any loss.
  void set_forced_unlock(bool unlock) noexcept { forced_unlock_ = unlock; }

  const RfTruth& truth() const noexcept { return truth_; }
  const AntennaPattern& antenna() const noexcept { return antenna_; }
  const Beacon& beacon() const noexcept { return beacon_; }
  const ReceiverParams& params() const noexcept { return params_; }
  /// (10/ln 10) √(2 / (C/N0 · T)) for a C/N0 in dB-Hz and T in s: the level's noise.
  static double level_sigma_db(double cn0_dbhz, double averaging_s) noexcept;

 private:
  struct Sample {
    std::int64_t t_ns = 0;
    double dt_s = 0.0;              ///< the span this sample stands for, ending at t_ns
    double amplitude = 0.0;         ///< carrier amplitude / clear-sky on-axis amplitude
    double noise = 0.0;             ///< the detector's noise over dt, same unit
    double n0_rel = 1.0;            ///< (N0 + I0) / clear-sky N0
    double interference_rel = 0.0;  ///< I / clear-sky C
    bool locked = false;
  };
  void update_lock(std::int64_t t_ns, double cn0_dbhz) noexcept;
  void push(const Sample& s) noexcept;
  const Sample& back(std::size_t k) const noexcept;  ///< k = 0: the newest

  ReceiverParams params_;
  AntennaPattern antenna_;
  Beacon beacon_;
  Scintillation scintillation_;
  Rng noise_rng_;
  double cn0_ref_ratio_;  ///< C/N0 clear sky, on axis, Hz
  std::int64_t step_ns_;
  std::int64_t averaging_ns_;
  std::int64_t latency_ns_;
  double lock_threshold_dbhz_;

  // Faults.
  std::int64_t fade_start_ns_ = 0;
  std::int64_t fade_ramp_ns_ = 0;
  double fade_from_db_ = 0.0;
  double fade_to_db_ = 0.0;
  double blockage_db_ = 0.0;
  double interference_rel_ = 0.0;
  bool forced_unlock_ = false;

  // Lock.
  bool locked_ = false;
  bool acquiring_ = false;
  std::int64_t acquiring_since_ns_ = 0;

  std::vector<Sample> ring_;  ///< sized at construction
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  RfTruth truth_;

  double fade_at(std::int64_t t_ns) const noexcept;
};

}  // namespace zenith::plant::rf
