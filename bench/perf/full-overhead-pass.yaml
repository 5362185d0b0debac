name: full-overhead-pass
description: "The bench's speed (docs/PERFORMANCE.md): a whole 500 km LEO pass through the zenith, horizon to horizon, in virtual time"
tags: [speed]
duration_s: 640
trajectory: {kind: pass, altitude_km: 500, max_elevation_deg: 89.9, heading_deg: 30, culmination_s: 320}
plant:
  profile: typical
  physics: {geometry_draw: {max_fraction: 0}}
  sensors: {zero_offset_draw: {max_fraction: 0}}
criteria:
  - {metric: telemetry_lost, max: 0}
  - {metric: pointing_error_rms_deg, max: 0.02}
