name: mc-ideal-low-workspace
description: "Ideal mounts (no build, assembly or site error; the typical profile's drives and encoders), a 500 km pass culminating at 30 deg, workspace mode: 20 draws"
tags: [accuracy, pass, monte-carlo, ideal-mount]
xfail: "over 20 ideal mounts with the typical profile's drives, encoders and wind the p95 of the RMS error is 0.0469 deg (PNT-2 0.02; median 0.028): a steady offset over the pass, from the upper encoders' eccentricity (0.01 deg each, at a drawn phase) acting as a zero offset, amplified by the estimator: through the zenith, without it the first 5 draws give 0.006-0.014 deg instead of 0.014-0.038 (docs/calibration.md)"
duration_s: 90
trajectory: {kind: pass, max_elevation_deg: 30, heading_deg: 135, culmination_s: 44}
# Draw j has the typical cases' seed 1000 + j: their drives, encoders and wind, without the
# build, assembly and site errors. What calibrated typical mounts are compared with (CAL-2).
monte_carlo: {draws: 20, seed: 1000}
plant: {profile: typical, ideal_mount: true}
controller: {mode: workspace}
criteria:
  - {metric: pointing_error_rms_deg, max: 0.02, window: {from_s: 20, to_s: 70}, over_draws: p95, req: PNT-2}
  - {metric: pointing_error_max_deg, max: 0.146, window: {from_s: 20, to_s: 70}, over_draws: p95, req: PNT-1}
  - {metric: track_error_max_deg, max: 0.01, window: {from_s: 20, to_s: 70}, req: PNT-4}
  - {metric: telemetry_lost, max: 0, req: TEL-1}
  - {metric: fault_latches, max: 0, req: SAF-3}
