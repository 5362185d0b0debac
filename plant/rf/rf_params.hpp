// The parameters of the plant's RF model (docs/plant-rf.md): the antenna, the beacon it listens
// to and the tracking receiver. Plain data with the defaults of docs/plant.md's `antenna:`,
// `beacon:` and `receiver:` tables (rf_param_tables.hpp declares their keys and ranges).
#pragma once

#include <cstdint>
#include <vector>

namespace zenith::plant::rf {

/// The longest averaging time and latency the receiver takes (its history is sized for them).
inline constexpr std::int64_t kMaxAveragingTimeMs = 1000;
inline constexpr std::int64_t kMaxLatencyMs = 500;

struct AntennaParams {
  double diameter_m = 1.2;
  double frequency_hz = 12e9;
  double aperture_efficiency = 0.65;  ///< peak gain only (peak_gain_dbi)
  /// Illumination at the rim below the centre: the pedestal C = 10^(−edge_taper_db/20).
  double edge_taper_db = 12.0;
};

/// A geostationary satellite seen from a station on the WGS 84 ellipsoid.
struct GeoBeaconParams {
  double station_latitude_deg = 48.1;
  double station_longitude_deg = 11.6;
  double station_height_m = 500.0;
  double satellite_longitude_deg = 13.0;  ///< mean longitude at t = 0
  double inclination_deg = 0.05;
  double node_phase_deg = 0.0;     ///< argument of latitude at t = 0 (0: at the node)
  double drift_deg_per_day = 0.0;  ///< of the mean longitude, east positive, per 86400 s
};

/// One row of a track beacon's table: the direction in the site frame at t_s.
struct TrackPoint {
  double t_s = 0.0;  ///< from the plant's start
  double az_deg = 0.0;
  double el_deg = 0.0;
};

enum class BeaconKind { geostationary, track };

struct BeaconParams {
  BeaconKind kind = BeaconKind::geostationary;
  GeoBeaconParams geostationary{};
  std::vector<TrackPoint> track;  ///< kind track: at least two rows, t_s increasing
};

struct ReceiverParams {
  double beacon_level_dbm = -70.0;       ///< clear sky, on axis, at the receiver's input
  double cn0_dbhz = 70.0;                ///< clear sky, on axis
  std::int64_t averaging_time_ms = 100;  ///< power-on value of the node's 0x2110
  double lock_threshold_dbhz = 40.0;     ///< power-on value of the node's 0x2111
  double lock_hysteresis_db = 3.0;       ///< regained at threshold + this
  std::int64_t reacquisition_ms = 2000;  ///< above threshold + hysteresis this long to lock
  std::int64_t latency_ms = 5;           ///< window end to transmission
  double scintillation_sigma_db = 0.1;   ///< 0: none
  double scintillation_corner_hz = 0.5;
  double system_noise_k = 150.0;     ///< clear sky; rain adds sky noise to it
  double if_bandwidth_hz = 10000.0;  ///< detector's band: interferer as noise, noise floor
};

/// The three sections together; what the RF model is built from.
struct RfConfig {
  AntennaParams antenna{};
  BeaconParams beacon{};
  ReceiverParams receiver{};
};

}  // namespace zenith::plant::rf
