name: leo-pass-overhead
description: "500 km LEO pass through zenith (max elevation 90 deg), workspace mode"
tags: [accuracy, pass]
duration_s: 70
trajectory:
  kind: pass
  altitude_km: 500
  max_elevation_deg: 90
  heading_deg: 30
  culmination_s: 39
plant:
  profile: typical
  physics: {geometry_draw: {max_fraction: 0}}
  sensors: {zero_offset_draw: {max_fraction: 0}}
criteria:
  # 0.0124 deg with the typical 5 m/s wind (docs/acu.md); 0.0030 deg without.
  - {metric: pointing_error_rms_deg, max: 0.015, window: {from_s: 20, to_s: 60}}
  - {metric: telemetry_lost, max: 0}
  - {metric: fault_latches, max: 0}   # the loop never gave up
