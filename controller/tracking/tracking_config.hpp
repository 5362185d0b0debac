// The tracking modes and their parameters (the `tracking:` table of docs/acu-config.md; the maths
// is in docs/acu.md, "Tracking"). Angles in radians, times in seconds or nanoseconds, levels in
// dB; defaults are for a 1.2 m dish at 12 GHz.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "controller/kinematics/conventions.hpp"

namespace zenith::ctl::tracking {

enum class TrackingMode : std::uint8_t {
  kProgram,      ///< program track alone: offset 0 (the fallback)
  kConicalScan,  ///< circle around the scan centre, synchronous demodulation
  kCrossScan,    ///< sweeps along both tangent axes, a parabola fitted to each
  kStepTrack,    ///< hill climbing with memory track and sidelobe guard (geostationary)
};

std::string_view to_string(TrackingMode mode) noexcept;
/// "program", "conical", "cross", "step"; nullopt for anything else.
std::optional<TrackingMode> parse_tracking_mode(std::string_view text) noexcept;

struct TrackingConfig {
  TrackingMode mode = TrackingMode::kProgram;
  /// θ3dB, half-power beamwidth: ≈ 70 λ/D degrees, 1.46° for 1.2 m at 12 GHz.
  double beamwidth_rad = deg_to_rad(1.458);
  /// Bound of the mean loss a scan costs on the beacon; sets the scan radius (scan_radius_rad).
  double scan_loss_db = 0.2;
  double scan_period_s = 2.0;          ///< conical scan: one circle
  double cross_axis_time_s = 4.0;      ///< cross scan: one sweep out and back along one axis
  double min_valid_fraction = 0.8;     ///< of a period's samples, for its estimate to count
  double correction_filter_s = 10.0;   ///< τ of the first-order filter on the beacon estimate
  double scan_memory_time_s = 30.0;    ///< scans: hold the correction this long without signal
  double correction_decay_s = 10.0;    ///< ... then decay it to program track with this τ
  double step_fraction = 0.05;         ///< step track: step size / θ3dB
  double settle_time_s = 0.3;          ///< after a step, before the dwell averages
  double dwell_time_s = 1.0;           ///< the level is averaged over this
  double hysteresis_db = 0.02;         ///< a step is accepted when the level rose by more
  double fade_margin_db = 3.0;         ///< a level this far below the tracked peak is a fade
  double step_memory_time_s = 1800.0;  ///< memory track follows its model this long
  double memory_window_s = 1800.0;     ///< corrections fitted by the memory track's line
  /// Sidelobe guard: a level more than this below expected_peak_dbm while locked is a sidelobe
  /// or a lost beam; 0 turns the guard off.
  double sidelobe_guard_db = 0.0;
  double expected_peak_dbm = -60.0;
  double search_pitch_fraction = 0.5;   ///< spiral search: distance between turns / θ3dB
  double search_radius_fraction = 3.0;  ///< ... out to this radius / θ3dB
  double search_speed_rad_s = deg_to_rad(0.5);
  std::int64_t receiver_latency_ns = 20'000'000;  ///< level's time = TPDO receive − this
};

/// The problem of the first unusable parameter ("tracking.beamwidth_deg: expected ..."), or empty.
std::string validate(const TrackingConfig& config);

/// Curvature of the main lobe near its peak: loss ≈ k θ² dB with k = 12 / θ3dB² (dB/rad²).
double loss_curvature_db_rad2(const TrackingConfig& config) noexcept;
/// Conical scan radius a: a loss of k a² on the circle, the bound on average: a = θ3 √(L/12).
double scan_radius_rad(const TrackingConfig& config) noexcept;
/// Cross scan amplitude w of a sine sweep, mean loss k w²/2 = the bound: w = θ3 √(2L/12).
double sweep_amplitude_rad(const TrackingConfig& config) noexcept;
/// Step track's step: step_fraction × θ3dB.
double step_size_rad(const TrackingConfig& config) noexcept;

}  // namespace zenith::ctl::tracking
